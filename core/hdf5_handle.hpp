#pragma once
// Closes an HDF5 identifier of any kind (file, group, dataset, type, space, attribute) when it
// leaves scope. For code that talks to the HDF5 C API directly; most code uses core::Hdf5File.
#include <hdf5.h>

namespace scincus::core {

class Hdf5Handle {
 public:
  explicit Hdf5Handle(hid_t id = -1) : id_(id) {}
  ~Hdf5Handle() {
    if (id_ >= 0) H5Idec_ref(id_);
  }
  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
};

}  // namespace scincus::core
