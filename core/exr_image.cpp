#include "core/exr_image.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>

#include <stdexcept>

namespace lg {

void write_exr_luminance(const std::string& path, int width, int height,
                         const std::vector<float>& values) {
  if (width <= 0 || height <= 0 || values.size() != size_t(width) * size_t(height))
    throw std::invalid_argument("write_exr_luminance: image size does not match the data");
  Imf::Header header(width, height);
  header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
  Imf::OutputFile file(path.c_str(), header);
  Imf::FrameBuffer fb;
  fb.insert("Y", Imf::Slice(Imf::FLOAT, (char*)values.data(), sizeof(float),
                            sizeof(float) * size_t(width)));
  file.setFrameBuffer(fb);
  file.writePixels(height);
}

}  // namespace lg
