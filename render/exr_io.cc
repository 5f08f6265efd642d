// OpenEXR output and input over in-memory streams, so all file access goes through FileSystem.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <half.h>

#include <algorithm>
#include <cstring>
#include <exception>

#include "render/image.h"

namespace voxstore::render {
namespace {

class StringOStream final : public Imf::OStream {
 public:
  explicit StringOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
  void write(const char c[], int n) override {
    if (pos_ + n > data_.size()) data_.resize(pos_ + n);
    std::memcpy(&data_[pos_], c, n);
    pos_ += n;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
  uint64_t pos_ = 0;
};

class StringIStream final : public Imf::IStream {
 public:
  StringIStream(const std::string& name, std::string data) : Imf::IStream(name.c_str()), data_(std::move(data)) {}
  bool read(char c[], int n) override {
    if (pos_ + n > data_.size()) throw std::runtime_error("unexpected end of file");
    std::memcpy(c, &data_[pos_], n);
    pos_ += n;
    return pos_ < data_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = pos; }

 private:
  std::string data_;
  uint64_t pos_ = 0;
};

constexpr const char* kColorChannels[4] = {"R", "G", "B", "A"};

}  // namespace

Status WriteExr(FileSystem* fs, const std::string& path, const Image& image, ExrPixelType type) {
  const size_t n = static_cast<size_t>(image.width) * image.height;
  std::vector<half> halves(type == ExrPixelType::kHalf ? n * 4 : 0);
  for (size_t i = 0; i < halves.size(); ++i) halves[i] = half(image.rgba[i]);
  try {
    Imf::Header header(image.width, image.height);
    const Imf::PixelType pt = type == ExrPixelType::kHalf ? Imf::HALF : Imf::FLOAT;
    Imf::FrameBuffer fb;
    for (int c = 0; c < 4; ++c) {
      header.channels().insert(kColorChannels[c], Imf::Channel(pt));
      char* base = type == ExrPixelType::kHalf ? reinterpret_cast<char*>(halves.data() + c)
                                               : reinterpret_cast<char*>(const_cast<float*>(image.rgba.data() + c));
      const size_t elem = type == ExrPixelType::kHalf ? sizeof(half) : sizeof(float);
      fb.insert(kColorChannels[c], Imf::Slice(pt, base, 4 * elem, 4 * elem * image.width));
    }
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(image.depth.data())),
                              sizeof(float), sizeof(float) * image.width));
    StringOStream stream(path);
    {
      Imf::OutputFile out(stream, header);
      out.setFrameBuffer(fb);
      out.writePixels(image.height);
    }
    return WriteFileAtomically(fs, path, stream.data());
  } catch (const std::exception& e) {
    return Status::IOError(path + ": OpenEXR encoding failed: " + e.what());
  }
}

Result<Image> ReadExr(FileSystem* fs, const std::string& path) {
  VOXSTORE_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(fs, path));
  try {
    StringIStream stream(path, std::move(bytes));
    Imf::InputFile in(stream);
    const Imath::Box2i dw = in.header().dataWindow();
    Image image(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
    for (const char* name : {"R", "G", "B", "A", "Z"}) {
      if (!in.header().channels().findChannel(name)) {
        return Status::Corruption(path + ": OpenEXR file has no " + name + " channel");
      }
    }
    Imf::FrameBuffer fb;
    const ptrdiff_t origin = static_cast<ptrdiff_t>(dw.min.x) + static_cast<ptrdiff_t>(dw.min.y) * image.width;
    for (int c = 0; c < 4; ++c) {
      fb.insert(kColorChannels[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(image.rgba.data() + c - 4 * origin),
                                              4 * sizeof(float), 4 * sizeof(float) * image.width));
    }
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(image.depth.data() - origin), sizeof(float),
                              sizeof(float) * image.width));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return image;
  } catch (const std::exception& e) {
    return Status::Corruption(path + ": not a readable OpenEXR file: " + e.what());
  }
}

}  // namespace voxstore::render
