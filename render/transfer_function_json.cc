// ParseTransferFunctionJson: the JSON form of TransferFunction (render/README.md), with one-line
// errors naming the file and the field.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "render/transfer_function.h"

namespace voxstore::render {
namespace {

using Json = nlohmann::json;

class Parser {
 public:
  explicit Parser(const std::string& what) : what_(what) {}

  Status Error(const std::string& field, const std::string& expected) const {
    return Status::InvalidArgument(what_ + ": " + field + ": expected " + expected);
  }

  // `n` finite numbers from the array `j` (named `field`).
  Status Numbers(const Json& j, const std::string& field, size_t n, double* out) const {
    const std::string expected = std::to_string(n) + " numbers";
    if (!j.is_array() || j.size() != n) return Error(field, expected);
    for (size_t i = 0; i < n; ++i) {
      if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) return Error(field, expected);
      out[i] = j[i].get<double>();
    }
    return Status::Ok();
  }

  const Json* Member(const Json& obj, const char* key) const {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  Status Required(const Json& obj, const std::string& prefix, const char* key, const Json** out) const {
    *out = Member(obj, key);
    if (!*out) return Error(prefix + key, "a value (missing)");
    return Status::Ok();
  }

  Status Color(const Json& j, const std::string& field, float out[3]) const {
    double c[3];
    VOXSTORE_RETURN_IF_ERROR(Numbers(j, field, 3, c));
    for (int i = 0; i < 3; ++i) {
      if (c[i] < 0 || c[i] > 1) return Error(field, "3 numbers in [0, 1]");
      out[i] = static_cast<float>(c[i]);
    }
    return Status::Ok();
  }

  Status Opacity(const Json& j, const std::string& field, float* out) const {
    if (!j.is_number() || !std::isfinite(j.get<double>()) || j.get<double>() < 0) {
      return Error(field, "a number >= 0");
    }
    *out = static_cast<float>(j.get<double>());
    return Status::Ok();
  }

  Result<TransferFunction> OneD(const Json& root) const {
    const Json* points;
    VOXSTORE_RETURN_IF_ERROR(Required(root, "", "points", &points));
    if (!points->is_array() || points->empty()) return Error("points", "a non-empty array");
    std::vector<TfPoint> out;
    for (size_t i = 0; i < points->size(); ++i) {
      const std::string field = "points[" + std::to_string(i) + "]";
      double p[5];
      VOXSTORE_RETURN_IF_ERROR(Numbers((*points)[i], field, 5, p));
      if (p[1] < 0 || p[1] > 1 || p[2] < 0 || p[2] > 1 || p[3] < 0 || p[3] > 1) {
        return Error(field, "[value, r, g, b, opacity] with r, g, b in [0, 1]");
      }
      if (p[4] < 0) return Error(field, "[value, r, g, b, opacity] with opacity >= 0");
      if (!out.empty() && p[0] < out.back().value) return Error(field + "[0]", "values in non-decreasing order");
      out.push_back({p[0], {float(p[1]), float(p[2]), float(p[3]), float(p[4])}});
    }
    return TransferFunction::OneD(std::move(out));
  }

  Status Widget(const Json& j, const std::string& prefix, TfWidget* w) const {
    if (!j.is_object()) return Error(prefix.substr(0, prefix.size() - 1), "an object");
    const Json* kind;
    VOXSTORE_RETURN_IF_ERROR(Required(j, prefix, "kind", &kind));
    const Json* color;
    const Json* opacity;
    VOXSTORE_RETURN_IF_ERROR(Required(j, prefix, "color", &color));
    VOXSTORE_RETURN_IF_ERROR(Required(j, prefix, "opacity", &opacity));
    VOXSTORE_RETURN_IF_ERROR(Color(*color, prefix + "color", w->color));
    VOXSTORE_RETURN_IF_ERROR(Opacity(*opacity, prefix + "opacity", &w->opacity));
    if (*kind == "box") {
      w->kind = TfWidget::Kind::kBox;
      const Json* value;
      VOXSTORE_RETURN_IF_ERROR(Required(j, prefix, "value", &value));
      double v[2], g[2] = {0, std::numeric_limits<double>::infinity()};
      VOXSTORE_RETURN_IF_ERROR(Numbers(*value, prefix + "value", 2, v));
      if (v[0] > v[1]) return Error(prefix + "value", "[low, high] with low <= high");
      if (const Json* gradient = Member(j, "gradient")) {
        VOXSTORE_RETURN_IF_ERROR(Numbers(*gradient, prefix + "gradient", 2, g));
        if (g[0] > g[1]) return Error(prefix + "gradient", "[low, high] with low <= high");
      }
      w->lo[0] = v[0], w->hi[0] = v[1], w->lo[1] = g[0], w->hi[1] = g[1];
      return Status::Ok();
    }
    if (*kind == "gaussian") {
      w->kind = TfWidget::Kind::kGaussian;
      const Json* center;
      const Json* width;
      VOXSTORE_RETURN_IF_ERROR(Required(j, prefix, "center", &center));
      VOXSTORE_RETURN_IF_ERROR(Required(j, prefix, "width", &width));
      VOXSTORE_RETURN_IF_ERROR(Numbers(*center, prefix + "center", 2, w->center));
      VOXSTORE_RETURN_IF_ERROR(Numbers(*width, prefix + "width", 2, w->width));
      if (!(w->width[0] > 0 && w->width[1] > 0)) return Error(prefix + "width", "2 numbers > 0");
      return Status::Ok();
    }
    return Error(prefix + "kind", "\"box\" or \"gaussian\"");
  }

  Result<TransferFunction> TwoD(const Json& root) const {
    const Json* widgets;
    VOXSTORE_RETURN_IF_ERROR(Required(root, "", "widgets", &widgets));
    if (!widgets->is_array() || widgets->empty()) return Error("widgets", "a non-empty array");
    std::vector<TfWidget> out(widgets->size());
    for (size_t i = 0; i < widgets->size(); ++i) {
      VOXSTORE_RETURN_IF_ERROR(Widget((*widgets)[i], "widgets[" + std::to_string(i) + "].", &out[i]));
    }
    return TransferFunction::TwoD(std::move(out));
  }

 private:
  const std::string& what_;
};

}  // namespace

Result<TransferFunction> ParseTransferFunctionJson(std::string_view json, const std::string& what) {
  const Json root = Json::parse(json, nullptr, /*allow_exceptions=*/false);
  const Parser parser(what);
  if (root.is_discarded()) return Status::InvalidArgument(what + ": not valid JSON");
  if (!root.is_object()) return parser.Error("(top level)", "an object");
  const auto type = root.find("type");
  if (type == root.end()) return parser.Error("type", "\"1d\" or \"2d\" (missing)");
  if (*type == "1d") return parser.OneD(root);
  if (*type == "2d") return parser.TwoD(root);
  return parser.Error("type", "\"1d\" or \"2d\"");
}

}  // namespace voxstore::render
