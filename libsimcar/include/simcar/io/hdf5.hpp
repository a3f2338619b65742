#pragma once
/// \file hdf5.hpp
/// A table of doubles as an HDF5 file (timeseries.h5), written whole or not at all as
/// AtomicFile writes CSV: under path + ".tmp", renamed into place by commit(). One dataset per
/// column at the file's root (float64, one dimension, chunked and extendible, named as the
/// column), each with the string attributes `unit` and `description` (fixed-length ASCII,
/// which h5py and MATLAB's h5read/h5readatt both read). Rows are buffered a chunk at a time, so
/// memory stays flat however long the table grows.
///
/// Built only when CMake finds HDF5 (libhdf5-dev): then SIMCAR_HAVE_HDF5 is defined and
/// create_hdf5_table exists. The table interface itself needs no HDF5 header.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace simcar::io {

struct Hdf5Column {
  std::string name;
  std::string unit;
  std::string description;
};

class Hdf5Table {
 public:
  virtual ~Hdf5Table() = default;  ///< removes the temporary file unless committed
  /// Appends one row: a value for every column, in column order. Throws OutputError naming
  /// the path when HDF5 cannot write.
  virtual void append(const double* row) = 0;
  /// Writes the rows still buffered, closes and syncs the temporary file (nothing renamed yet).
  virtual void close() = 0;
  /// Closes (if not yet closed) and renames into place.
  virtual void commit() = 0;
};

#ifdef SIMCAR_HAVE_HDF5
/// A new table at `path` (written to path + ".tmp" until commit). Throws OutputError naming
/// the path when it cannot be created. HDF5 calls are serialised (Debian's HDF5 is not
/// thread-safe): tables may be written from several threads.
std::unique_ptr<Hdf5Table> create_hdf5_table(const std::string& path, const std::vector<Hdf5Column>& columns,
                                             std::size_t chunk_rows = 1024);
#endif

}  // namespace simcar::io
