// A table of doubles as an HDF5 file: see simcar/io/hdf5.hpp. Compiled only with HDF5.
#include "simcar/io/hdf5.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <system_error>

#include "simcar/core/error.hpp"

namespace simcar::io {

namespace {

namespace fs = std::filesystem;

// Debian's libhdf5 is built without its thread-safety option: one HDF5 call at a time
std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

class Table final : public Hdf5Table {
 public:
  Table(const std::string& path, const std::vector<Hdf5Column>& columns, std::size_t chunk_rows)
      : path_(path), tmp_(path + ".tmp"), chunk_(chunk_rows == 0 ? 1 : chunk_rows), buffers_(columns.size()) {
    std::lock_guard<std::mutex> lock(hdf5_mutex());
    try {
      create(columns);
    } catch (...) {  // no handle and no file left behind
      release();
      std::error_code ec;
      fs::remove(tmp_, ec);
      throw;
    }
  }

  ~Table() override {
    std::lock_guard<std::mutex> lock(hdf5_mutex());
    release();
    if (!committed_) {
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }

  void append(const double* row) override {
    for (std::size_t k = 0; k < buffers_.size(); ++k) buffers_[k].push_back(row[k]);
    if (++buffered_ == chunk_) {
      std::lock_guard<std::mutex> lock(hdf5_mutex());
      flush();
    }
  }

  void close() override {
    if (closed_) return;
    {
      std::lock_guard<std::mutex> lock(hdf5_mutex());
      flush();
      const bool flushed = H5Fflush(file_, H5F_SCOPE_LOCAL) >= 0;
      const bool released = release();
      if (!flushed || !released) fail("writing the output file failed");
    }
    closed_ = true;
    // the data on the disk before the rename makes it visible
    const int fd = ::open(tmp_.c_str(), O_RDONLY);
    const bool synced = fd >= 0 && ::fsync(fd) == 0;
    if (fd >= 0) ::close(fd);
    if (!synced) throw OutputError(path_ + ": writing the output file failed (cannot sync it)");
  }

  void commit() override {
    close();
    std::error_code ec;
    fs::rename(tmp_, path_, ec);
    if (ec) throw OutputError(path_ + ": cannot put the output file in place (" + ec.message() + ")");
    committed_ = true;
  }

 private:
  void create(const std::vector<Hdf5Column>& columns) {
    // A file whose close failed (a full disk) stays open inside HDF5, and HDF5's own clean-up
    // at exit then crashed closing it (SIGSEGV after the OutputError was reported): that
    // clean-up is left out, every file being closed here (release). It must be asked before
    // HDF5 starts; in a program that started HDF5 already the call fails and changes nothing.
    static const bool no_atexit = H5dont_atexit() >= 0;
    (void)no_atexit;
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become OutputError, not a stack on stderr
    file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) fail("cannot create the output file");
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = chunk_;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const hid_t space = H5Screate_simple(1, &zero, &unlimited);
      const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
      H5Pset_chunk(dcpl, 1, &chunk);
      const hid_t ds =
          H5Dcreate2(file_, columns[k].name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
      H5Pclose(dcpl);
      H5Sclose(space);
      if (ds < 0) fail("cannot create the dataset " + columns[k].name);
      datasets_.push_back(ds);
      attribute(ds, "unit", columns[k].unit);
      attribute(ds, "description", columns[k].description);
      buffers_[k].reserve(chunk_);
    }
  }

  [[noreturn]] void fail(const std::string& what) const { throw OutputError(path_ + ": " + what + " (HDF5)"); }

  // a fixed-length ASCII string attribute (MATLAB's h5readatt and h5py read it as text)
  void attribute(hid_t ds, const char* name, const std::string& value) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.empty() ? 1 : value.size());
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attr = H5Acreate2(ds, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    const bool ok = attr >= 0 && H5Awrite(attr, type, value.c_str()) >= 0;
    if (attr >= 0) H5Aclose(attr);
    H5Sclose(space);
    H5Tclose(type);
    if (!ok) fail(std::string("cannot write the attribute ") + name);
  }

  // the buffered rows onto the end of every dataset (the caller holds the mutex)
  void flush() {
    if (buffered_ == 0) return;
    const hsize_t start = rows_, count = buffered_, size = rows_ + buffered_;
    for (std::size_t k = 0; k < datasets_.size(); ++k) {
      const hid_t ds = datasets_[k];
      bool ok = H5Dset_extent(ds, &size) >= 0;
      const hid_t file_space = H5Dget_space(ds);
      const hid_t mem_space = H5Screate_simple(1, &count, nullptr);
      ok = ok && file_space >= 0 &&
           H5Sselect_hyperslab(file_space, H5S_SELECT_SET, &start, nullptr, &count, nullptr) >= 0 &&
           H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem_space, file_space, H5P_DEFAULT, buffers_[k].data()) >= 0;
      H5Sclose(mem_space);
      if (file_space >= 0) H5Sclose(file_space);
      if (!ok) fail("writing the dataset failed");
      buffers_[k].clear();
    }
    rows_ += buffered_;
    buffered_ = 0;
  }

  // closes every handle; false if HDF5 reported a failure (the caller holds the mutex)
  bool release() {
    bool ok = true;
    for (hid_t ds : datasets_) ok = H5Dclose(ds) >= 0 && ok;
    datasets_.clear();
    // a close that fails leaves the file open inside HDF5, and any later attempt to close it
    // (H5Idec_ref, or the library's clean-up at exit) crashes in H5F__close_cb (Debian 12's HDF5
    // 1.10.8): the identifier is dropped and the handle, with its memory inside HDF5 (about
    // 1.3 MB, which LeakSanitizer reports), left to the process's end
    if (file_ >= 0) ok = H5Fclose(file_) >= 0 && ok;
    file_ = -1;
    return ok;
  }

  std::string path_, tmp_;
  std::size_t chunk_;
  std::vector<std::vector<double>> buffers_;
  std::vector<hid_t> datasets_;
  hid_t file_ = -1;
  std::size_t buffered_ = 0;
  hsize_t rows_ = 0;
  bool closed_ = false, committed_ = false;
};

}  // namespace

std::unique_ptr<Hdf5Table> create_hdf5_table(const std::string& path, const std::vector<Hdf5Column>& columns,
                                             std::size_t chunk_rows) {
  return std::make_unique<Table>(path, columns, chunk_rows);
}

}  // namespace simcar::io
