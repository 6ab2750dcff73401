// The sample package's one function.
#include "uap_sample/sample.hpp"
namespace uap::sample {
int answer() { return 42; }
}  // namespace uap::sample
