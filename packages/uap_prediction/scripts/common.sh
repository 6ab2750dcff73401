# Shared set-up of the model-set scripts (sourced): one BLAS thread per process (members and suites
# already run in parallel processes, TOOLCHAIN §3), the package and repository folders, the uap
# binary ($1, default `uap` on the PATH) and the training data (out/uap_prediction_data in the
# repository, or $UAP_PREDICTION_DATA).
set -euo pipefail
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
repo="$(cd "$here/../.." && pwd)"
uap="${1:-uap}"
data="${UAP_PREDICTION_DATA:-$repo/out/uap_prediction_data}"
