// The text readers' number parser (text_numbers.h) for meshfilters.mesh_files.
#include <nanobind/ndarray.h>

#include <cstdint>
#include <vector>

#include "bindings.h"
#include "text_numbers.h"

namespace nb = nanobind;

namespace mfpy {
namespace {

template <class T>
nb::object as_array(std::vector<T>&& v) {
  auto* owner = new std::vector<T>(std::move(v));
  nb::capsule free_it(owner, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, T, nb::ndim<1>>(owner->data(), {owner->size()}, free_it));
}

}  // namespace

void bind_io(nb::module_& m) {
  m.def(
      "parse_numbers",
      [](nb::bytes text, bool integers) -> nb::object {
        const char* p = text.c_str();
        const std::size_t n = text.size();
        bool ok;
        if (integers) {
          std::vector<std::int64_t> out;
          {
            nb::gil_scoped_release release;  // the bytes object is immutable and held by the caller
            ok = mf::parse_int64s(p, n, out);
          }
          return ok ? as_array(std::move(out)) : nb::none();
        }
        std::vector<double> out;
        {
          nb::gil_scoped_release release;
          ok = mf::parse_doubles(p, n, out);
        }
        return ok ? as_array(std::move(out)) : nb::none();
      },
      nb::arg("text"), nb::arg("integers") = false,
      "Every whitespace-separated number of `text` (bytes) as a float64 (int64 with integers=True) "
      "array, or None when a token is not one.");
}

}  // namespace mfpy
