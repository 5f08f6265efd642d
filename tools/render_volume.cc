#include "tools/render_volume.h"

#include "tools/format.h"

namespace voxstore::tools {

Result<std::shared_ptr<const Step>> OpenStoreStep(FileSystem* fs, const std::string& store, int64_t timestep) {
  VOXSTORE_ASSIGN_OR_RETURN(std::unique_ptr<Store> opened, Store::Open(store, fs));
  return opened->OpenStep(timestep);
}

Status CheckIsoValue(double iso, ScalarType type) {
  if (iso >= ScalarTypeLowest(type) && iso <= ScalarTypeMax(type)) return Status::Ok();
  return Status::InvalidArgument("--iso " + FormatFixed(iso, 3) + ": outside the " + std::string(ScalarTypeName(type)) +
                                 " range [" + FormatFixed(ScalarTypeLowest(type), 0) + ", " +
                                 FormatFixed(ScalarTypeMax(type), 0) + "]");
}

}  // namespace voxstore::tools
