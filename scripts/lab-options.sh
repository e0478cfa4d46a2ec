# Sourced by the training scripts: their common options and the motion-lab they run.
#   --threads N   worker threads (0: all cores; the default)
#   --build DIR   the build folder holding tools/motion-lab (default build/release;
#                 the release preset is configured and motion-lab built when it is missing)
# Sets `threads` and `lab`; any other option is an error (exit 2).
threads=0
build=build/release
while (($#)); do
  case "$1" in
    --threads) threads=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
if [[ ! -x "$build/tools/motion-lab" ]]; then
  cmake --preset release
  cmake --build --preset release --target motion-lab
fi
lab="$build/tools/motion-lab"
