# Sourced by the set-up scripts of Python venvs (setup_reference.sh, setup_export.sh, setup_python.sh): makes a venv
# hold its pinned packages, idempotently. The caller sets `venv`, `python` and the array
# `requirements`, and defines `venv_satisfied` (exit 0 when the venv imports what it must) and
# `report_versions` (prints what it holds); it may define `pre_install`, run before the
# requirements are installed (e.g. torch from another index). Prints the venv's path as the last line.

# ensure_venv TAG: the venv of the caller's settings, created or completed when it falls short.
ensure_venv() {
  local tag=$1
  if venv_satisfied; then
    echo "$tag: $venv already satisfied" >&2
  else
    if [ ! -x "$venv/bin/python" ]; then
      echo "$tag: creating venv $venv" >&2
      mkdir -p "$(dirname "$venv")"
      rm -rf "$venv"
      "$python" -m venv "$venv"
    fi
    if declare -F pre_install > /dev/null; then pre_install; fi
    echo "$tag: installing ${requirements[*]}" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${requirements[@]}" >&2
    if ! venv_satisfied; then
      echo "$tag: $venv still lacks ${requirements[*]} after installing" >&2
      exit 1
    fi
  fi
  report_versions
  echo "$venv"
}
