#include "reports/judging/judge_page.h"

#include <filesystem>

#include "engine/io/json_text.h"
#include "engine/io/sha256.h"
#include "engine/io/write_atomic.h"
#include "reports/judging/judge_plan.h"

namespace atlas {
namespace {

// JSON safe inside a <script> element: ASCII only, and no "</" that could close it.
std::string script_json(const nlohmann::json& j) {
  std::string s = json_ascii_text(j);
  std::string out;
  for (size_t k = 0; k < s.size(); ++k) {
    if (s[k] == '<') {
      out += "\\u003c";
      continue;
    }
    out += s[k];
  }
  return out;
}

const char* kPage = R"PAGE(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>atlas-bench: judge the bundles</title>
<style>
body{font-family:system-ui,sans-serif;margin:1.5em;max-width:1200px}
#bundle img{width:100%;max-width:1100px;border:1px solid #ccc;image-rendering:pixelated}
.sides{display:flex;max-width:1100px;font-weight:bold}.sides span{flex:1;text-align:center}
.criterion{display:flex;align-items:center;gap:.6em;margin:.3em 0;padding:.2em .4em}
.criterion.current{background:#fff6d5}
.criterion .name{width:14em}
.criterion .question{color:#555;font-size:.9em;flex:1}
button.chosen{background:#2a6;color:#fff}
#prompt{font-size:1.3em;margin:.4em 0}
textarea{width:100%;height:8em;font-family:monospace}
.keys{color:#555}
</style></head><body>
<h1>Which object is better?</h1>
<p class="keys">Each bundle shows two objects, <b>left</b> and <b>right</b>: four views in colour above the same
views as normal maps. For each question choose left, right or tie. Keys: <b>&larr;</b> or <b>A</b> left,
<b>&rarr;</b> or <b>L</b> right, <b>&darr;</b> or <b>T</b> tie (for the highlighted question); <b>N</b> / <b>P</b>
next / previous bundle. Progress stays in this browser (and in the page's address, so a reload keeps it); <b>Export</b> saves judgments.jsonl for
<code>atlas-bench judge import</code>.</p>
<p>Judge name: <input id="judge-name" value="human"> <span id="progress"></span></p>
<div id="bundle"><div id="prompt"></div><div class="sides"><span>left</span><span>right</span></div><img id="image" alt="the two objects of this bundle"><div id="criteria"></div></div>
<p><button id="prev">Previous</button> <button id="next">Next</button> <button id="export">Export judgments.jsonl</button></p>
<textarea id="export-text" readonly placeholder="exported judgments appear here too"></textarea>
<script type="application/json" id="plan">@PLAN@</script>
<script>
(function(){
const plan = JSON.parse(document.getElementById('plan').textContent);
const key = 'atlas-bench-judge:' + plan.id;
let state = {judge: 'human', answers: {}, at: 0};
// Progress is kept twice: in localStorage (for reopening the page) and in the address's fragment (for a reload;
// a file: page's localStorage is not reliably the same area from one load to the next in Chromium).
function restore(text){ try { const s = JSON.parse(text); if (s && s.answers && (s.plan === undefined || s.plan === plan.id)) { state = s; return true; } } catch (e) {} return false; }
const hashKey = '#progress=';
if (!(location.hash.startsWith(hashKey) && restore(decodeURIComponent(location.hash.slice(hashKey.length)))))
  try { restore(localStorage.getItem(key)); } catch (e) {}
state.plan = plan.id;
const nameBox = document.getElementById('judge-name');
nameBox.value = state.judge;
const setName = () => { state.judge = nameBox.value.trim().replace(/^human:/, '') || 'human'; save(); };
nameBox.addEventListener('input', setName);
nameBox.addEventListener('change', setName);
function save(){
  const text = JSON.stringify(state);
  try { localStorage.setItem(key, text); } catch (e) {}
  location.replace(hashKey + encodeURIComponent(text));  // same document: only the fragment changes
}
function answers(b){ return state.answers[b.bundle] || (state.answers[b.bundle] = {}); }
function current(b){ const a = answers(b); return b.criteria.findIndex(c => !(c.id in a)); }
function answered(){ let n = 0; for (const b of plan.bundles) for (const c of b.criteria) if (answers(b)[c.id]) n++; return n; }
function total(){ let n = 0; for (const b of plan.bundles) n += b.criteria.length; return n; }
function choose(b, cid, winner){
  const wasOpen = current(b) >= 0;
  answers(b)[cid] = {winner: winner, time: new Date().toISOString().replace(/\.\d+Z$/, 'Z')};
  save();
  if (wasOpen && current(b) < 0 && state.at + 1 < plan.bundles.length) state.at++;  // finished it: on to the next
  show();
}
function show(){
  const b = plan.bundles[state.at];
  document.getElementById('progress').textContent =
    'bundle ' + (state.at + 1) + ' of ' + plan.bundles.length + '; ' + answered() + ' of ' + total() + ' answers';
  document.getElementById('prompt').textContent = '"' + b.prompt + '" (' + b.prompt_id + ')';
  document.getElementById('image').src = b.image;
  const box = document.getElementById('criteria');
  box.textContent = '';
  const cur = current(b);
  b.criteria.forEach((c, k) => {
    const row = document.createElement('div');
    row.className = 'criterion' + (k === cur ? ' current' : '');
    row.dataset.criterion = c.id;
    const name = document.createElement('span'); name.className = 'name'; name.textContent = c.name; row.appendChild(name);
    for (const w of ['left', 'tie', 'right']) {
      const btn = document.createElement('button');
      btn.textContent = w; btn.dataset.winner = w; btn.dataset.criterion = c.id;
      if (answers(b)[c.id] && answers(b)[c.id].winner === w) btn.className = 'chosen';
      btn.addEventListener('click', () => choose(b, c.id, w));
      row.appendChild(btn);
    }
    const q = document.createElement('span'); q.className = 'question'; q.textContent = c.question; row.appendChild(q);
    box.appendChild(row);
  });
  save();
}
function exportLines(){
  const lines = [];
  for (const b of plan.bundles) for (const c of b.criteria) {
    const a = answers(b)[c.id];
    if (!a) continue;
    lines.push(JSON.stringify({prompt: b.prompt_id, left: b.left, right: b.right, criterion: c.id, winner: a.winner,
                               judge: 'human:' + state.judge, bundle: b.bundle, time: a.time, rows: b.rows || ''}));
  }
  return lines.length ? lines.join('\n') + '\n' : '';
}
document.getElementById('prev').addEventListener('click', () => { if (state.at > 0) state.at--; show(); });
document.getElementById('next').addEventListener('click', () => { if (state.at + 1 < plan.bundles.length) state.at++; show(); });
document.getElementById('export').addEventListener('click', () => {
  const text = exportLines();
  document.getElementById('export-text').value = text;
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], {type: 'application/x-ndjson'}));
  a.download = 'judgments.jsonl';
  document.body.appendChild(a); a.click(); a.remove();
});
document.addEventListener('keydown', (e) => {
  if (e.target === nameBox || e.target.tagName === 'TEXTAREA' || e.ctrlKey || e.metaKey || e.altKey || e.repeat) return;  // not Ctrl+A, a held key
  const b = plan.bundles[state.at], cur = current(b);
  const k = e.key.toLowerCase();
  const w = (k === 'arrowleft' || k === 'a') ? 'left' : (k === 'arrowright' || k === 'l') ? 'right' :
            (k === 'arrowdown' || k === 't') ? 'tie' : null;
  if (w && cur >= 0) { e.preventDefault(); choose(b, b.criteria[cur].id, w); }
  else if (k === 'n') document.getElementById('next').click();
  else if (k === 'p') document.getElementById('prev').click();
});
show();
})();
</script>
<script>window.addEventListener('load',()=>{for(const i of document.images)i.dataset.naturalWidth=i.naturalWidth;})</script>
</body></html>
)PAGE";

}  // namespace

std::string write_judge_page(const std::string& store) {
  namespace fs = std::filesystem;
  const std::vector<nlohmann::json> bundles = read_bundles(store);
  nlohmann::json plan = {{"bundles", bundles}};
  plan["id"] = sha256_hex(json_text(plan, -1)).substr(0, 16);
  std::string page = kPage;
  page.replace(page.find("@PLAN@"), 6, script_json(plan));
  const std::string path = (fs::path(store) / "judging" / "judge.html").string();
  write_file_atomic(path, page);
  return path;
}

}  // namespace atlas
