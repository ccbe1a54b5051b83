// The definition of the layout guard (coop/model/abi.hpp) for the layout this library is
// compiled with: its name encodes EIGEN_MAX_STATIC_ALIGN_BYTES and EIGEN_DEFAULT_ALIGN_BYTES.
#include "coop/model/abi.hpp"

namespace coop::abi {

int COOP_ABI_LAYOUT() {
  return EIGEN_MAX_STATIC_ALIGN_BYTES;
}

}  // namespace coop::abi
