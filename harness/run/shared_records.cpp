#include "harness/run/shared_records.h"

#include <chrono>
#include <exception>

#include "engine/io/sha256.h"

namespace atlas {
namespace {

/// A digest of what the metrics read from the mesh: its id, vertices and faces, bit for bit.
std::string content_key(const std::string& id, const Mesh& m) {
  std::string bytes = id;
  bytes.push_back('\0');
  bytes.append(reinterpret_cast<const char*>(m.V.data()), sizeof(double) * size_t(m.V.size()));
  bytes.append(reinterpret_cast<const char*>(m.F.data()), sizeof(int) * size_t(m.F.size()));
  return sha256_hex(bytes);
}

}  // namespace

void SharedRecords::fill(const std::string& id, const Mesh& upright, const Physics& physics, const MetricList& metrics,
                         nlohmann::json& record, std::map<std::string, double>* seconds, const std::string& files_root,
                         const std::string& prompt) {
  const std::string key = content_key(id, upright);
  std::promise<nlohmann::json> mine;
  std::shared_future<nlohmann::json> result;
  bool compute = false;
  {
    std::lock_guard<std::mutex> guard(lock_);
    auto it = done_.find(key);
    if (it == done_.end()) {
      result = mine.get_future().share();
      done_.emplace(key, result);
      compute = true;
    } else {
      result = it->second;
    }
  }
  if (compute) {
    nlohmann::json part = nlohmann::json::object();
    try {
      fill_record(id, upright, physics, metrics, part, seconds, files_root, prompt);
      mine.set_value(part);
    } catch (...) {
      mine.set_exception(std::current_exception());
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const nlohmann::json& part = result.get();  // rethrows a shared failure
  if (!compute && seconds != nullptr)
    (*seconds)["shared_wait"] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  record.update(part);
}

}  // namespace atlas
