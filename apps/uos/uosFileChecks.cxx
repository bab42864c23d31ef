/*=========================================================================
 *
 *  Copyright NumFOCUS and the UnionOfSpheres contributors
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         http://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#include "uosFileChecks.h"

#include "itkImageIOFactory.h"
#include "itksys/SystemTools.hxx"
#include "itk_zlib.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace uos
{
namespace
{

using itk::ImageIOBase;

/** Every refusal: an ExceptionObject whose description is `message`. */
[[noreturn]] void
Fail(const std::string & message)
{
  throw itk::ExceptionObject(__FILE__, __LINE__, message, "uos");
}

/** The bytes of a gzip file once inflated; throws when its stream ends early (a file cut short). */
std::uint64_t
InflatedSize(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  z_stream      stream{};
  if (inflateInit2(&stream, 16 + MAX_WBITS) != Z_OK)
  {
    Fail("cannot inflate " + path);
  }
  std::vector<char>          input(1 << 16);
  std::vector<unsigned char> output(1 << 16);
  std::uint64_t              total = 0;
  int                        status = Z_OK;
  while (status != Z_STREAM_END && file)
  {
    file.read(input.data(), static_cast<std::streamsize>(input.size()));
    stream.next_in = reinterpret_cast<unsigned char *>(input.data());
    stream.avail_in = static_cast<unsigned int>(file.gcount());
    if (stream.avail_in == 0)
    {
      break;
    }
    do
    {
      stream.next_out = output.data();
      stream.avail_out = static_cast<unsigned int>(output.size());
      status = inflate(&stream, Z_NO_FLUSH);
      total += output.size() - stream.avail_out;
    } while (status == Z_OK && stream.avail_out == 0);
    if (status != Z_OK && status != Z_STREAM_END)
    {
      break;
    }
  }
  inflateEnd(&stream);
  if (status != Z_STREAM_END)
  {
    Fail("the file " + path + " is cut short or damaged: its compressed data end after " + std::to_string(total) +
         " bytes, before the stream does");
  }
  return total;
}

/** Throws when a MetaImage file holds fewer bytes of pixels than its header claims: `claimed`
 * raw, or its CompressedDataSize when compressed (lists and patterns of files are not checked). */
void
CheckMetaImageData(const std::string & path, std::uint64_t claimed)
{
  std::ifstream file(path, std::ios::binary);
  bool          compressed = false;
  std::uint64_t compressedSize = 0;
  for (std::string line; std::getline(file, line);)
  {
    const auto equals = line.find('=');
    if (equals == std::string::npos)
    {
      continue;
    }
    std::string key = line.substr(0, equals);
    std::string value = line.substr(equals + 1);
    key.erase(key.find_last_not_of(" \t\r") + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r") + 1);
    if (key == "CompressedData")
    {
      compressed = value == "True" || value == "true";
    }
    else if (key == "CompressedDataSize")
    {
      compressedSize = std::strtoull(value.c_str(), nullptr, 10);
    }
    if (key != "ElementDataFile" || value == "LIST" || value.find('%') != std::string::npos)
    {
      continue;
    }
    std::uint64_t held = 0;
    if (value == "LOCAL")
    {
      held = itksys::SystemTools::FileLength(path) - static_cast<std::uint64_t>(file.tellg());
    }
    else
    {
      const std::string directory = itksys::SystemTools::GetFilenamePath(path);
      const std::string data = directory.empty() ? value : directory + "/" + value;
      held = itksys::SystemTools::FileExists(data) ? itksys::SystemTools::FileLength(data) : 0;
    }
    const std::uint64_t needed = compressed ? compressedSize : claimed;
    if (held < needed)
    {
      Fail(path + " is cut short: its header claims " + std::to_string(needed) + " bytes of " +
           (compressed ? "compressed " : "") + "pixels, the file holds " + std::to_string(held));
    }
    return;
  }
}

/** ITK's NRRD reader takes a spacing or direction of nan or inf as 1 mm, and its MetaImage reader
 * fails on them with a stale "No such file or directory": the header's geometry fields are read
 * for them here, from the header's first 64 KiB (a text header ends long before). */
void
CheckTextHeaderGeometry(const std::string & path, const std::vector<std::string> & fields)
{
  std::ifstream file(path, std::ios::binary);
  std::string   head(1 << 16, '\0');
  file.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(file.gcount()));
  std::istringstream lines(head);
  for (std::string line; std::getline(lines, line) && !line.empty() && line != "\r";)
  {
    const std::string lower = itksys::SystemTools::LowerCase(line);
    if (lower.rfind("elementdatafile", 0) == 0)
    {
      return;
    }
    for (const auto & field : fields)
    {
      if (lower.rfind(field, 0) == 0 &&
          (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos))
      {
        Fail(path + " has a geometry that is not finite ('" + line + "'); a voxel size must be positive and finite");
      }
    }
  }
}

/** The 348 bytes of a NIfTI-1 or Analyze 7.5 header, read with gzread (which reads .nii, .nii.gz and
 * .hdr alike), in either byte order. */
class NiftiHeader
{
public:
  explicit NiftiHeader(const std::string & path)
  {
    const gzFile file = gzopen(path.c_str(), "rb");
    if (!file)
    {
      return;
    }
    const int read = gzread(file, m_Bytes, Size);
    gzclose(file);
    // A big-endian header reads its size, 348, only with its bytes swapped.
    std::int32_t declaredSize = 0;
    std::memcpy(&declaredSize, m_Bytes, sizeof(declaredSize));
    m_Swapped = declaredSize != Size;
    m_Valid = read == Size && this->At<std::int32_t>(0) == Size;
  }

  /** Whether the file starts with such a header. */
  bool
  IsValid() const
  {
    return m_Valid;
  }

  /** The value at byte `offset`, in the header's byte order. */
  template <typename T>
  T
  At(std::size_t offset) const
  {
    unsigned char bytes[sizeof(T)];
    for (std::size_t k = 0; k < sizeof(T); ++k)
    {
      bytes[k] = m_Bytes[offset + (m_Swapped ? sizeof(T) - 1 - k : k)];
    }
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

private:
  static constexpr int Size = 348;
  unsigned char        m_Bytes[Size]{};
  bool                 m_Swapped{ false };
  bool                 m_Valid{ false };
};

/** ITK's NIfTI reader takes a voxel size (pixdim) of nan, inf or 0 as 1 mm; the header is read for
 * it here. */
void
CheckNiftiVoxelSize(const std::string & path)
{
  const NiftiHeader header(path);
  if (!header.IsValid())
  {
    return; // not NIfTI-1: ITK's reader says what it is
  }
  const auto dimensions = header.At<std::int16_t>(40);
  for (std::int16_t d = 1; d <= std::min<std::int16_t>(dimensions, 3); ++d)
  {
    const auto voxelSize = header.At<float>(76 + 4 * static_cast<std::size_t>(d));
    if (!std::isfinite(voxelSize) || voxelSize == 0.0f)
    {
      std::ostringstream value;
      value << voxelSize;
      Fail(path + " has a voxel size of " + value.str() + " along axis " + std::to_string(d - 1) +
           " in its header (pixdim); a voxel size must be positive and finite");
    }
  }
}

/** libpng aborts the process on a PNG file cut inside its header chunks (ITK 5.2 sets no error
 * handler for reading the header), and ITK reports a cut image data chunk without naming what is
 * missing: the chunks are walked here, up to IEND, against the file's size. */
void
CheckPngChunks(const std::string & path)
{
  std::ifstream       file(path, std::ios::binary);
  const std::uint64_t size = itksys::SystemTools::FileLength(path);
  char                signature[8] = {};
  file.read(signature, sizeof(signature));
  if (!file || std::string(signature, sizeof(signature)) != std::string("\x89PNG\r\n\x1a\n", 8))
  {
    return; // not PNG: ITK's reader says what it is
  }
  std::uint64_t at = sizeof(signature);
  while (true)
  {
    unsigned char header[8] = {};
    file.seekg(static_cast<std::streamoff>(at));
    if (at + sizeof(header) > size || !file.read(reinterpret_cast<char *>(header), sizeof(header)))
    {
      Fail(path + " is cut short or damaged: it ends at byte " + std::to_string(size) +
           ", inside the header of a PNG chunk and before the IEND chunk");
    }
    const std::uint64_t length = (std::uint64_t{ header[0] } << 24) | (std::uint64_t{ header[1] } << 16) |
                                 (std::uint64_t{ header[2] } << 8) | std::uint64_t{ header[3] };
    const std::string type(reinterpret_cast<const char *>(header + 4), 4);
    // A chunk is its length and type, its data, and a 4-byte CRC.
    if (at + 12 + length > size)
    {
      Fail(path + " is cut short or damaged: its PNG chunk '" + type + "' at byte " + std::to_string(at) + " claims " +
           std::to_string(length) + " bytes, and " + std::to_string(size - std::min(size, at + 12)) + " remain");
    }
    if (type == "IEND")
    {
      return;
    }
    if (type == "IHDR" && length >= 8)
    {
      // libpng aborts the process on a width or height of 0 (its limit is 2^31 - 1).
      unsigned char extent[8] = {};
      file.read(reinterpret_cast<char *>(extent), sizeof(extent));
      for (const unsigned int d : { 0u, 1u })
      {
        const std::uint64_t pixels = (std::uint64_t{ extent[4 * d] } << 24) |
                                     (std::uint64_t{ extent[4 * d + 1] } << 16) |
                                     (std::uint64_t{ extent[4 * d + 2] } << 8) | std::uint64_t{ extent[4 * d + 3] };
        if (pixels == 0 || pixels > 0x7fffffffu)
        {
          Fail(path + " is damaged: its PNG header (IHDR) gives a " + (d == 0 ? "width" : "height") + " of " +
               std::to_string(pixels) + " pixels");
        }
      }
    }
    at += 12 + length;
  }
}

/** ITK's JPEG reader crashes on a JPEG file cut inside its header segments and reads one cut in its
 * image data without a word, the rest made up: the segments are walked here up to the start of
 * the scan, and the end-of-image marker looked for after it. */
void
CheckJpegMarkers(const std::string & path)
{
  std::ifstream                    stream(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (bytes.size() < 2 || bytes[0] != 0xFF || bytes[1] != 0xD8)
  {
    return; // not JPEG: ITK's reader says what it is
  }
  const auto  damaged = [&path](const std::string & what) { Fail(path + " is cut short or damaged: " + what); };
  std::size_t at = 2;
  while (true)
  {
    // A marker may be preceded by fill bytes 0xFF.
    while (at + 2 < bytes.size() && bytes[at] == 0xFF && bytes[at + 1] == 0xFF)
    {
      ++at;
    }
    if (at + 4 > bytes.size() || bytes[at] != 0xFF)
    {
      damaged("it ends, or holds no JPEG marker, at byte " + std::to_string(at) + ", before the image data");
    }
    const unsigned    marker = bytes[at + 1];
    const std::size_t length = (std::size_t{ bytes[at + 2] } << 8) | bytes[at + 3];
    // A segment is its 2-byte marker and the `length` bytes that follow, the length field included.
    if (at + 2 + length > bytes.size())
    {
      damaged("its JPEG segment at byte " + std::to_string(at) + " claims " + std::to_string(length) + " bytes, and " +
              std::to_string(bytes.size() - at - 2) + " remain");
    }
    at += 2 + length;
    if (marker == 0xDA)
    {
      break; // start of scan: the entropy-coded data follow
    }
  }
  for (std::size_t k = at; k + 1 < bytes.size(); ++k)
  {
    if (bytes[k] == 0xFF && bytes[k + 1] == 0xD9)
    {
      return;
    }
  }
  damaged("its image data end at byte " + std::to_string(bytes.size()) + " without the JPEG end-of-image marker");
}

/** Whether `path` ends with `tail`, ignoring case. */
bool
EndsWith(const std::string & path, const std::string & tail)
{
  const std::string lower = itksys::SystemTools::LowerCase(path);
  return lower.size() >= tail.size() && lower.compare(lower.size() - tail.size(), tail.size(), tail) == 0;
}

/** The header checks of the formats whose ITK readers take a broken geometry as 1 mm. */
void
CheckHeaderGeometry(const std::string & path)
{
  if (EndsWith(path, ".nrrd") || EndsWith(path, ".nhdr"))
  {
    CheckTextHeaderGeometry(path, { "spacings:", "space directions:", "space origin:", "thicknesses:" });
  }
  else if (EndsWith(path, ".mha") || EndsWith(path, ".mhd"))
  {
    CheckTextHeaderGeometry(path,
                            { "elementspacing",
                              "elementsize",
                              "offset",
                              "origin",
                              "position",
                              "transformmatrix",
                              "rotation",
                              "orientation",
                              "centerofrotation" });
  }
  else if (EndsWith(path, ".nii") || EndsWith(path, ".nii.gz") || EndsWith(path, ".hdr"))
  {
    CheckNiftiVoxelSize(path);
  }
}

/** The bytes of a legacy VTK image file after its header (the line that starts its point data:
 * LOOKUP_TABLE, COLOR_SCALARS, VECTORS or TENSORS), and whether the data are ASCII; the largest
 * count when no such line comes in the first 64, a layout left to ITK's reader. ITK's VTK image
 * reader fills what a file cut short lacks with zeros, without a word. */
std::pair<std::uint64_t, bool>
VtkImageDataBytes(const std::string & path)
{
  std::ifstream file(path, std::ios::binary);
  bool          ascii = false;
  std::string   line;
  for (int k = 0; k < 64 && std::getline(file, line); ++k)
  {
    const std::string upper = itksys::SystemTools::UpperCase(line);
    ascii = ascii || upper.rfind("ASCII", 0) == 0;
    for (const char * start : { "LOOKUP_TABLE", "COLOR_SCALARS", "VECTORS", "TENSORS" })
    {
      if (upper.rfind(start, 0) == 0)
      {
        return { itksys::SystemTools::FileLength(path) - static_cast<std::uint64_t>(file.tellg()), ascii };
      }
    }
  }
  return { std::numeric_limits<std::uint64_t>::max(), ascii };
}

/** Throws when the file holds fewer bytes of pixels than the header claims. */
void
CheckPixelBytes(const ImageIOBase & io, const std::string & path)
{
  std::uint64_t claimed = io.GetImageSizeInBytes();
  std::uint64_t held = claimed;
  if (EndsWith(path, ".nii") || EndsWith(path, ".nii.gz") || EndsWith(path, ".hdr"))
  {
    // A NIfTI file, or an Analyze or NIfTI pair (the pixels in the .img or .img.gz beside the .hdr),
    // from vox_offset on. ITK reads a scaled file (scl_slope) as floats: the file holds its own
    // datatype, whose bits per voxel (bitpix, all components) the header gives.
    const NiftiHeader header(path);
    const std::string pairedPixels = path.substr(0, path.size() - 4) + ".img";
    if (EndsWith(path, ".nii.gz"))
    {
      held = InflatedSize(path);
    }
    else if (EndsWith(path, ".nii"))
    {
      held = itksys::SystemTools::FileLength(path);
    }
    else
    {
      held = itksys::SystemTools::FileExists(pairedPixels)           ? itksys::SystemTools::FileLength(pairedPixels)
             : itksys::SystemTools::FileExists(pairedPixels + ".gz") ? InflatedSize(pairedPixels + ".gz")
                                                                     : 0;
    }
    if (header.IsValid())
    {
      const auto bitsPerVoxel = header.At<std::int16_t>(72);
      const auto offset = static_cast<std::uint64_t>(std::max(0.0f, header.At<float>(108)));
      claimed = bitsPerVoxel > 0 ? io.GetImageSizeInPixels() * static_cast<std::uint64_t>(bitsPerVoxel) / 8 : claimed;
      held = held > offset ? held - offset : 0;
    }
  }
  else if (EndsWith(path, ".gz"))
  {
    held = InflatedSize(path);
  }
  else if (EndsWith(path, ".mha") || EndsWith(path, ".mhd"))
  {
    CheckMetaImageData(path, claimed);
  }
  else if (EndsWith(path, ".vtk"))
  {
    const auto [bytes, ascii] = VtkImageDataBytes(path);
    held = bytes;
    // ASCII holds a value in at least two bytes, a digit and a separator.
    claimed = ascii ? 2 * io.GetImageSizeInPixels() * io.GetNumberOfComponents() : claimed;
  }
  if (held < claimed)
  {
    Fail(path + " is cut short: its header claims " + std::to_string(claimed) + " bytes of pixels, the file holds " +
         std::to_string(held));
  }
}

} // namespace

void
CheckImageFileIsWhole(const std::string & path)
{
  std::ifstream stream(path, std::ios::binary);
  unsigned char head[132] = {};
  stream.read(reinterpret_cast<char *>(head), sizeof(head));
  const auto held = static_cast<std::size_t>(stream.gcount());
  if (held == sizeof(head) && std::string(reinterpret_cast<const char *>(head) + 128, 4) == "DICM")
  {
    VolumeIO::CheckDicomFileIsWhole(path);
  }
  else if (held >= 8 && std::string(reinterpret_cast<const char *>(head), 8) == std::string("\x89PNG\r\n\x1a\n", 8))
  {
    CheckPngChunks(path);
  }
  else if (held >= 2 && head[0] == 0xFF && head[1] == 0xD8)
  {
    CheckJpegMarkers(path);
  }
}

ImageIOBase::Pointer
CheckImageFile(const std::string & path)
{
  if (!itksys::SystemTools::FileExists(path))
  {
    Fail("cannot read " + path + ": no such file");
  }
  // Before any ITK reader looks at it: some of them abort the process on a damaged file.
  CheckImageFileIsWhole(path);
  CheckHeaderGeometry(path);
  auto io = VolumeIO::ReadImageInformation(path);
  CheckPixelBytes(*io, path);
  return io;
}

} // namespace uos
