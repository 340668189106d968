// meshfilters._core: arrays in, arrays out; the GIL is released while the core solves.
#include "bindings.h"

NB_MODULE(_core, m) {
  m.doc() = "meshfilters C++ core (private: use the meshfilters package)";
  mfpy::bind_common(m);
  mfpy::bind_sparsify(m);
  mfpy::bind_denoise(m);
  mfpy::bind_io(m);
}
