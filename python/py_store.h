// PyStore: the object behind voxstore.Store (store_bindings.cc), shared with the other bindings
// (render_bindings.cc) that take a Store.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "python/errors.h"
#include "voxstore/store.h"

namespace voxstore::python {

// One Python Store object. The store is shared with the calls in flight, so close() from one
// thread never pulls it from under another thread's query.
class PyStore {
 public:
  explicit PyStore(std::unique_ptr<Store> store) : store_(std::move(store)), path_(store_->path()) {}

  // The open store, or InvalidArgumentError once closed.
  std::shared_ptr<Store> Get() const {
    std::lock_guard lock(mu_);
    if (!store_) ThrowStatus(Status::InvalidArgument("store " + path_ + " is closed"));
    return store_;
  }
  void Close() {
    std::lock_guard lock(mu_);
    store_.reset();
  }
  bool closed() const {
    std::lock_guard lock(mu_);
    return !store_;
  }
  const std::string& path() const { return path_; }

 private:
  mutable std::mutex mu_;
  std::shared_ptr<Store> store_;
  std::string path_;
};

}  // namespace voxstore::python
