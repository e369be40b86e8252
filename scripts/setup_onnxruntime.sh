#!/usr/bin/env bash
# Installs ONNX Runtime's C++ API (pinned version) into the cache, idempotently and never
# system-wide, for the CLIP metric:
#   $ATLAS_BENCH_CACHE/onnxruntime-<version>/lib      libonnxruntime.so.<version> and its .so.1 / .so links,
#                                                      taken from the PyPI wheel of that version;
#   $ATLAS_BENCH_CACHE/onnxruntime-<version>/include  the C and C++ API headers, from Debian trixie's
#                                                      libonnxruntime-dev of the same version (bookworm has
#                                                      none; trixie's library needs glibc 2.38, so only its
#                                                      headers are used).
# No single package carries both. The library's symbols are versioned, so both halves must be the
# same version. The trixie package is fetched with a private apt configuration whose mirror is the
# one this machine's own apt sources name; nothing is installed through dpkg.
#
#   ATLAS_BENCH_CACHE  cache root (default: $HOME/.cache/atlas-bench)
#   PIP                pip command used to fetch the wheel (default: the reference venv's pip)
set -euo pipefail

cache="${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}"
version="1.21.0"             # also ATLAS_ORT_VERSION in CMakeLists.txt
deb_version="1.21.0+dfsg-1"
root="$cache/onnxruntime-$version"

if [ -f "$root/.installed" ] && [ -f "$root/lib/libonnxruntime.so.$version" ] \
   && [ -f "$root/include/onnxruntime_cxx_api.h" ]; then
  echo "setup_onnxruntime: $root already installed" >&2
  exit 0
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/root/lib" "$work/root/include"

# The library, from the wheel.
pip="${PIP:-$cache/venv-ref/bin/python -m pip}"
echo "setup_onnxruntime: fetching the onnxruntime==$version wheel" >&2
$pip download --quiet --disable-pip-version-check --no-deps --only-binary :all: \
  -d "$work/wheel" "onnxruntime==$version" >&2
wheel="$(ls "$work"/wheel/onnxruntime-"$version"-*.whl | head -n 1)"
python3 - "$wheel" "$work/root/lib" "$version" <<'EOF'
import sys, zipfile, os
wheel, dest, version = sys.argv[1:4]
name = f"onnxruntime/capi/libonnxruntime.so.{version}"
with zipfile.ZipFile(wheel) as z:
    with z.open(name) as src, open(os.path.join(dest, f"libonnxruntime.so.{version}"), "wb") as out:
        out.write(src.read())
EOF
ln -s "libonnxruntime.so.$version" "$work/root/lib/libonnxruntime.so.1"
ln -s "libonnxruntime.so.1" "$work/root/lib/libonnxruntime.so"

# The headers, from trixie's -dev package, fetched with a private apt state.
sources=/etc/apt/sources.list.d/debian.sources
mirror=""
if [ -f "$sources" ]; then
  mirror="$(awk '/^URIs:/ && $2 !~ /security/ {print $2; exit}' "$sources")"
fi
if [ -z "$mirror" ] && [ -f /etc/apt/sources.list ]; then
  mirror="$(awk '$1 == "deb" && $0 !~ /security/ {for (i = 2; i <= NF; ++i) if ($i ~ /:\/\//) {print $i; exit}}' /etc/apt/sources.list)"
fi
if [ -z "$mirror" ]; then
  echo "setup_onnxruntime: no Debian mirror found in this machine's apt sources" >&2
  exit 1
fi
apt_root="$work/apt"
mkdir -p "$apt_root/etc/apt/sources.list.d" "$apt_root/etc/apt/preferences.d" \
         "$apt_root/var/lib/apt/lists/partial" "$apt_root/var/cache/apt/archives/partial" \
         "$apt_root/var/lib/dpkg"
touch "$apt_root/var/lib/dpkg/status"
echo "deb [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] $mirror trixie main" \
  > "$apt_root/etc/apt/sources.list"
apt_opts=(-o "Dir=$apt_root" -o "Dir::Etc=$apt_root/etc/apt" -o "Dir::State=$apt_root/var/lib/apt"
          -o "Dir::Cache=$apt_root/var/cache/apt" -o "Dir::State::status=$apt_root/var/lib/dpkg/status"
          -o "Debug::NoLocking=1" -o "APT::Sandbox::User=root" -o "APT::Architecture=amd64")
echo "setup_onnxruntime: fetching trixie's libonnxruntime-dev $deb_version (headers only)" >&2
apt-get "${apt_opts[@]}" update -qq >&2
(cd "$work" && apt-get "${apt_opts[@]}" download -qq "libonnxruntime-dev=$deb_version" >&2)
dpkg-deb -x "$work"/libonnxruntime-dev_*.deb "$work/dev"
cp -r "$work/dev/usr/include/onnxruntime/." "$work/root/include/"
api_version="$(awk '/#define ORT_API_VERSION/ {print $3}' "$work/root/include/onnxruntime_c_api.h")"
if [ "$api_version" != "$(echo "$version" | cut -d. -f2)" ]; then
  echo "setup_onnxruntime: headers declare ORT_API_VERSION $api_version, not the one of $version" >&2
  exit 1
fi

touch "$work/root/.installed"
rm -rf "$root" && mkdir -p "$(dirname "$root")" && mv "$work/root" "$root"
echo "setup_onnxruntime: installed ONNX Runtime $version in $root" >&2
