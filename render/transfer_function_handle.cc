// The public TransferFunction (voxstore/render.h): a shared, immutable render::TransferFunction.
#include <utility>

#include "render/transfer_function.h"
#include "voxstore/render.h"

namespace voxstore {

TransferFunction::TransferFunction(std::shared_ptr<const render::TransferFunction> function)
    : function_(std::move(function)) {}

Result<TransferFunction> TransferFunction::FromJson(std::string_view json, const std::string& what) {
  VOXSTORE_ASSIGN_OR_RETURN(render::TransferFunction parsed, render::ParseTransferFunctionJson(json, what));
  return TransferFunction(std::make_shared<const render::TransferFunction>(std::move(parsed)));
}

Result<TransferFunction> TransferFunction::Preset(std::string_view name, ScalarType type) {
  VOXSTORE_ASSIGN_OR_RETURN(render::TransferFunction preset,
                            render::PresetTransferFunction(name, HounsfieldOffset(type)));
  return TransferFunction(std::make_shared<const render::TransferFunction>(std::move(preset)));
}

double HounsfieldOffset(ScalarType type) {
  return type == ScalarType::kUint8 || type == ScalarType::kUint16 ? 1024 : 0;
}

std::vector<std::string> TransferFunction::PresetNames() { return render::TransferFunctionPresetNames(); }

bool TransferFunction::uses_gradient() const { return function_->uses_gradient(); }

}  // namespace voxstore
