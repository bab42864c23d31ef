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
#include "itkUnionOfSpheresVolumeIO.h"

#include "itkGDCMImageIO.h"
#include "itkGDCMSeriesFileNames.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkImageSeriesReader.h"
#include "itkExtractImageFilter.h"
#include "itkMetaDataObject.h"
#include "itkUnionOfSpheresImageStages.h"
#include "itksys/Directory.hxx"
#include "itksys/SystemTools.hxx"
#include "gdcmItem.h"
#include "gdcmReader.h"
#include "gdcmSequenceOfItems.h"
#include "gdcmUIDGenerator.h"
#include "gdcmWriter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <numeric>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace itk
{
namespace UnionOfSpheresVolumeIO
{
namespace
{

/** Every refusal: an ExceptionObject whose description is `message`. */
[[noreturn]] void
Fail(const std::string & message)
{
  throw ExceptionObject(__FILE__, __LINE__, message, "UnionOfSpheresVolumeIO");
}

std::string
TagValue(const MetaDataDictionary & tags, const std::string & key)
{
  std::string value;
  ExposeMetaData<std::string>(tags, key, value);
  return value;
}

std::vector<double>
ParseNumbers(const std::string & text)
{
  std::vector<double> numbers;
  std::string         item;
  std::istringstream  stream(text);
  while (std::getline(stream, item, '\\'))
  {
    numbers.push_back(std::strtod(item.c_str(), nullptr));
  }
  return numbers;
}

/** Throws for a 4D image, a voxel size that is not positive and finite, or a direction matrix that
 * is not orthonormal, as the image IO read them. */
void
CheckGridOfHeader(const ImageIOBase & io, const std::string & path)
{
  const unsigned int dimensions = io.GetNumberOfDimensions();
  for (unsigned int d = 3; d < dimensions; ++d)
  {
    if (io.GetDimensions(d) > 1)
    {
      Fail(path + " has " + std::to_string(dimensions) + " dimensions (" + std::to_string(io.GetDimensions(d)) +
           " along axis " + std::to_string(d) + "); give one 2D or 3D image");
    }
  }
  const unsigned int spatial = std::min(dimensions, 3u);
  for (unsigned int d = 0; d < spatial; ++d)
  {
    if (!(io.GetSpacing(d) > 0.0) || !std::isfinite(io.GetSpacing(d)))
    {
      Fail(path + " has a voxel size of " + std::to_string(io.GetSpacing(d)) + " along axis " + std::to_string(d) +
           "; a voxel size must be positive and finite");
    }
    for (unsigned int e = 0; e < spatial; ++e)
    {
      double dot = 0.0;
      for (unsigned int r = 0; r < spatial; ++r)
      {
        dot += io.GetDirection(d)[r] * io.GetDirection(e)[r];
      }
      if (std::abs(dot - (d == e ? 1.0 : 0.0)) > 1e-4)
      {
        Fail(path + " has a direction matrix that is not orthonormal (" +
             (d == e
                ? "its column " + std::to_string(d) + " has the length " + std::to_string(std::sqrt(dot)) + ", not 1"
                : "its columns " + std::to_string(d) + " and " + std::to_string(e) + " have the dot product " +
                    std::to_string(dot) + ", not 0") +
             ")");
      }
    }
  }
}

/** Positions of the slices along their normal, from ImagePositionPatient and
 * ImageOrientationPatient; throws for a missing slice or uneven spacing. */
void
CheckSlicePositions(const ImageSeriesReader<VolumeType>::DictionaryArrayType & tags,
                    const std::vector<std::string> &                           files)
{
  std::vector<double> positions;
  for (const auto * slice : tags)
  {
    const auto position = ParseNumbers(TagValue(*slice, "0020|0032"));
    const auto orientation = ParseNumbers(TagValue(*slice, "0020|0037"));
    if (position.size() != 3 || orientation.size() != 6)
    {
      return; // no patient geometry (secondary capture): the reader's order stands
    }
    const double normal[3] = { orientation[1] * orientation[5] - orientation[2] * orientation[4],
                               orientation[2] * orientation[3] - orientation[0] * orientation[5],
                               orientation[0] * orientation[4] - orientation[1] * orientation[3] };
    positions.push_back(normal[0] * position[0] + normal[1] * position[1] + normal[2] * position[2]);
  }
  // A slice given twice (a copied file) sorts anywhere, so name both instead of the gap it makes.
  std::vector<std::size_t> order(positions.size());
  std::iota(order.begin(), order.end(), std::size_t{ 0 });
  std::sort(
    order.begin(), order.end(), [&positions](std::size_t a, std::size_t b) { return positions[a] < positions[b]; });
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    if (positions[order[k]] - positions[order[k - 1]] < 1e-3)
    {
      std::ostringstream message;
      message << "the series has two slices at one position (" << positions[order[k]]
              << " mm along the slice normal): " << itksys::SystemTools::GetFilenameName(files[order[k - 1]]) << " and "
              << itksys::SystemTools::GetFilenameName(files[order[k]]) << "; remove one";
      Fail(message.str());
    }
  }
  if (positions.size() < 3)
  {
    return;
  }
  std::vector<double> gaps;
  for (std::size_t k = 1; k < positions.size(); ++k)
  {
    gaps.push_back(std::abs(positions[k] - positions[k - 1]));
  }
  std::vector<double> sorted = gaps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double usual = sorted[sorted.size() / 2];
  for (std::size_t k = 0; k < gaps.size(); ++k)
  {
    if (gaps[k] > 1.5 * usual || gaps[k] < 0.5 * usual)
    {
      std::ostringstream message;
      message << "the series has " << (gaps[k] > 1.5 * usual ? "a missing slice" : "uneven slices") << " between "
              << itksys::SystemTools::GetFilenameName(files[k]) << " and "
              << itksys::SystemTools::GetFilenameName(files[k + 1]) << " (" << gaps[k] << " mm apart, usually " << usual
              << " mm)";
      Fail(message.str());
    }
  }
}

VolumeFile
ReadDicomSeries(const std::string & directory)
{
  itksys::Directory listing;
  listing.Load(directory);
  for (unsigned long k = 0; k < listing.GetNumberOfFiles(); ++k)
  {
    const std::string file = directory + "/" + listing.GetFile(k);
    if (!itksys::SystemTools::FileIsDirectory(file))
    {
      CheckDicomFileIsWhole(file);
    }
  }
  const auto names = GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(directory);
  const auto & series = names->GetSeriesUIDs();
  if (series.empty())
  {
    Fail("no DICOM series in " + directory);
  }
  if (series.size() > 1)
  {
    std::string list;
    for (const auto & uid : series)
    {
      list += "\n  " + uid;
    }
    Fail(directory + " holds " + std::to_string(series.size()) + " DICOM series; give a directory with one:" + list);
  }
  VolumeFile result;
  result.Files = names->GetFileNames(series.front());
  const auto io = GDCMImageIO::New();
  const auto reader = ImageSeriesReader<VolumeType>::New();
  reader->SetImageIO(io);
  reader->SetFileNames(result.Files);
  reader->Update();
  CheckSlicePositions(*reader->GetMetaDataDictionaryArray(), result.Files);
  result.Image = reader->GetOutput();
  result.Component = io->GetComponentType();
  result.FromDicom = true;
  result.Tags = *reader->GetMetaDataDictionaryArray()->front();
  return result;
}

std::string
DicomNumber(double value)
{
  std::ostringstream text;
  text << std::setprecision(10) << value;
  return text.str();
}

template <typename TPixel>
typename Image<TPixel, 3>::Pointer
RoundedCopy(const VolumeType * volume)
{
  using Output = Image<TPixel, 3>;
  auto output = Output::New();
  output->CopyInformation(volume);
  output->SetRegions(volume->GetLargestPossibleRegion());
  output->Allocate();
  ImageRegionConstIterator<VolumeType> in(volume, volume->GetLargestPossibleRegion());
  ImageRegionIterator<Output>          out(output, output->GetLargestPossibleRegion());
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    out.Set(UnionOfSpheresImageStages::ToPixel<TPixel>(static_cast<double>(in.Get())));
  }
  return output;
}

/** A UI data element: the value padded to an even length with a NUL, as DICOM has it. */
gdcm::DataElement
UidElement(uint16_t group, uint16_t element, std::string uid)
{
  if (uid.size() % 2 != 0)
  {
    uid.push_back('\0');
  }
  gdcm::DataElement uidElement(gdcm::Tag(group, element));
  uidElement.SetVR(gdcm::VR::UI);
  uidElement.SetByteValue(uid.data(), static_cast<uint32_t>(uid.size()));
  return uidElement;
}

/** Adds to a written DICOM file a Source Image Sequence (0008,2112) that names the instances of
 * class `sopClass` it was derived from; ITK's GDCMImageIO writes no sequence, GDCM does. */
void
AddSourceImageSequence(const std::string & file, const std::string & sopClass, const std::vector<std::string> & sources)
{
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read())
  {
    Fail("cannot read back " + file + " to add its Source Image Sequence");
  }
  const gdcm::SmartPointer<gdcm::SequenceOfItems> sequence = new gdcm::SequenceOfItems;
  sequence->SetLengthToUndefined();
  for (const auto & source : sources)
  {
    gdcm::Item item;
    item.SetVLToUndefined();
    item.GetNestedDataSet().Insert(UidElement(0x0008, 0x1150, sopClass));
    item.GetNestedDataSet().Insert(UidElement(0x0008, 0x1155, source));
    sequence->AddItem(item);
  }
  gdcm::DataElement element(gdcm::Tag(0x0008, 0x2112));
  element.SetVR(gdcm::VR::SQ);
  element.SetValue(*sequence);
  element.SetVLToUndefined();
  reader.GetFile().GetDataSet().Replace(element);
  gdcm::Writer writer;
  writer.SetFile(reader.GetFile());
  writer.SetFileName(file.c_str());
  if (!writer.Write())
  {
    Fail("cannot write " + file + " with its Source Image Sequence");
  }
}

/** The tags every slice of the new series shares: the source's (a DICOM source's first slice, or
 * none), without those of its grid, pixel scaling and identity, with a new series, and the grid
 * of `volume`. */
MetaDataDictionary
SeriesTags(const MetaDataDictionary & source, const VolumeType * volume)
{
  MetaDataDictionary common = source;
  for (const char * stale : { "0028|1050",
                              "0028|1051",
                              "0028|1052",
                              "0028|1053",
                              "0028|1054",
                              "0020|1041",
                              "0008|0018",
                              "0002|0003",
                              "0028|0100",
                              "0028|0101",
                              "0028|0102",
                              "0028|0103" })
  {
    common.Erase(stale);
  }
  const auto setIfMissing = [&common](const std::string & key, const std::string & value) {
    if (TagValue(common, key).empty())
    {
      EncapsulateMetaData<std::string>(common, key, value);
    }
  };
  // A source without DICOM tags is written as MR image storage: secondary capture, GDCM's default,
  // carries no patient geometry.
  setIfMissing("0008|0016", "1.2.840.10008.5.1.4.1.1.4");
  setIfMissing("0008|0060", "OT");
  setIfMissing("0028|0004", "MONOCHROME2");
  setIfMissing("0010|0010", "Anonymous");
  setIfMissing("0020|000d", NewDicomUid());
  setIfMissing("0020|0052", NewDicomUid());
  if (TagValue(source, "0008|0016").empty())
  {
    // The MR image module's required attributes, unknown for a source without DICOM tags: empty
    // where the standard allows it, research mode and no variant where it does not.
    for (const char * unknown : { "0008|0070",
                                  "0020|1040",
                                  "0018|0022",
                                  "0018|0023",
                                  "0018|0080",
                                  "0018|0081",
                                  "0018|0091",
                                  "0018|5100",
                                  "0010|0020",
                                  "0020|0010" })
    {
      setIfMissing(unknown, "");
    }
    setIfMissing("0018|0020", "RM");
    setIfMissing("0018|0021", "NONE");
  }
  EncapsulateMetaData<std::string>(common, "0020|000e", NewDicomUid());
  EncapsulateMetaData<std::string>(common, "0008|103e", "UnionOfSpheres slice interpolation");
  // A new series number; on a CT the stored values are Hounsfield units (GDCM would say US).
  const std::string sourceSeries = TagValue(source, "0020|0011");
  EncapsulateMetaData<std::string>(
    common, "0020|0011", std::to_string(1000 + (sourceSeries.empty() ? 0 : std::atoi(sourceSeries.c_str()) % 100000)));
  if (TagValue(common, "0008|0060").rfind("CT", 0) == 0)
  {
    EncapsulateMetaData<std::string>(common, "0028|1054", "HU");
  }
  const auto & spacing = volume->GetSpacing();
  const auto & direction = volume->GetDirection();
  EncapsulateMetaData<std::string>(common, "0028|0030", DicomNumber(spacing[1]) + "\\" + DicomNumber(spacing[0]));
  EncapsulateMetaData<std::string>(common, "0018|0050", DicomNumber(spacing[2]));
  EncapsulateMetaData<std::string>(common, "0018|0088", DicomNumber(spacing[2]));
  EncapsulateMetaData<std::string>(common,
                                   "0020|0037",
                                   DicomNumber(direction[0][0]) + "\\" + DicomNumber(direction[1][0]) + "\\" +
                                     DicomNumber(direction[2][0]) + "\\" + DicomNumber(direction[0][1]) + "\\" +
                                     DicomNumber(direction[1][1]) + "\\" + DicomNumber(direction[2][1]));
  return common;
}

/** The ImageType (0008,0008) of the new series' slices: acquired ones keep the source's; made ones
 * say DERIVED\SECONDARY, with the source's later values. */
struct SliceImageTypes
{
  std::string Acquired{};
  std::string Made{};
};

SliceImageTypes
ImageTypesOf(const MetaDataDictionary & source, bool ct)
{
  std::vector<std::string> sourceType;
  std::istringstream       values(TagValue(source, "0008|0008"));
  for (std::string value; std::getline(values, value, '\\');)
  {
    sourceType.push_back(value.substr(0, value.find_last_not_of(' ') + 1));
  }
  std::string laterValues;
  for (std::size_t v = 2; v < sourceType.size(); ++v)
  {
    laterValues += "\\" + sourceType[v];
  }
  if (sourceType.size() < 3)
  {
    // The CT and MR images' third value: a cross-section, or (MR) nothing more known.
    laterValues = ct ? "\\AXIAL" : "\\OTHER";
  }
  return { sourceType.size() >= 2 ? sourceType[0] + "\\" + sourceType[1] + laterValues
                                  : "ORIGINAL\\PRIMARY" + laterValues,
           "DERIVED\\SECONDARY" + laterValues };
}

/** Each made slice names the acquired slices on either side of it, those it was derived from. */
void
AddSourceImageSequences(const std::vector<MetaDataDictionary> & slices, const std::vector<std::string> & files,
                        const std::function<bool(SizeValueType)> & isAcquired)
{
  for (SizeValueType k = 0; k < slices.size(); ++k)
  {
    if (isAcquired(k))
    {
      continue;
    }
    std::vector<std::string> sources;
    for (SizeValueType before = k; before-- > 0;)
    {
      if (isAcquired(before))
      {
        sources.push_back(TagValue(slices[before], "0008|0018"));
        break;
      }
    }
    for (SizeValueType after = k + 1; after < slices.size(); ++after)
    {
      if (isAcquired(after))
      {
        sources.push_back(TagValue(slices[after], "0008|0018"));
        break;
      }
    }
    if (!sources.empty())
    {
      AddSourceImageSequence(files[k], TagValue(slices[k], "0008|0016"), sources);
    }
  }
}

template <typename TPixel>
void
WriteDicomSeries(const VolumeType * volume, const std::string & directory, const MetaDataDictionary & source,
                 const std::vector<bool> & acquired)
{
  using Output = Image<TPixel, 3>;
  const auto               image = RoundedCopy<TPixel>(volume);
  const SizeValueType      count = image->GetLargestPossibleRegion().GetSize(2);
  const MetaDataDictionary common = SeriesTags(source, volume);
  const SliceImageTypes    types = ImageTypesOf(source, TagValue(common, "0008|0060").rfind("CT", 0) == 0);
  const auto               isAcquired = [&acquired](SizeValueType k) {
    return acquired.empty() || (k < acquired.size() && acquired[k]);
  };
  std::vector<MetaDataDictionary> slices(count, common);
  std::vector<std::string>        files;
  for (SizeValueType k = 0; k < count; ++k)
  {
    VolumeType::PointType position;
    image->TransformIndexToPhysicalPoint({ { 0, 0, static_cast<IndexValueType>(k) } }, position);
    EncapsulateMetaData<std::string>(slices[k],
                                     "0020|0032",
                                     DicomNumber(position[0]) + "\\" + DicomNumber(position[1]) + "\\" +
                                       DicomNumber(position[2]));
    EncapsulateMetaData<std::string>(slices[k], "0020|0013", std::to_string(k + 1));
    EncapsulateMetaData<std::string>(slices[k], "0008|0018", NewDicomUid());
    EncapsulateMetaData<std::string>(slices[k], "0008|0008", isAcquired(k) ? types.Acquired : types.Made);
    if (!isAcquired(k))
    {
      EncapsulateMetaData<std::string>(
        slices[k], "0008|2111", "Interpolated between acquired slices by UnionOfSpheres (correspondence field)");
    }
    char name[32];
    std::snprintf(name, sizeof(name), "IM%05lu.dcm", static_cast<unsigned long>(k + 1));
    files.push_back(directory + "/" + name);
  }
  // Each slice is written as a one-slice volume, so that GDCM takes SpacingBetweenSlices from its
  // spacing (ImageSeriesWriter hands it 2D slices of spacing 1 along the normal).
  for (SizeValueType k = 0; k < count; ++k)
  {
    auto region = image->GetLargestPossibleRegion();
    region.SetIndex(2, region.GetIndex(2) + static_cast<IndexValueType>(k));
    region.SetSize(2, 1);
    const auto slice = ExtractImageFilter<Output, Output>::New();
    slice->SetInput(image);
    slice->SetExtractionRegion(region);
    slice->SetDirectionCollapseToIdentity();
    const auto io = GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    io->SetMetaDataDictionary(slices[k]);
    const auto writer = ImageFileWriter<Output>::New();
    writer->SetInput(slice->GetOutput());
    writer->SetImageIO(io);
    writer->SetFileName(files[k]);
    writer->UseInputMetaDataDictionaryOff();
    writer->Update();
  }
  AddSourceImageSequences(slices, files, isAcquired);
}

template <typename TPixel>
void
WriteImageFile(const VolumeType * volume, const std::string & path)
{
  const auto writer = ImageFileWriter<Image<TPixel, 3>>::New();
  writer->SetInput(RoundedCopy<TPixel>(volume));
  writer->SetFileName(path);
  writer->UseCompressionOn();
  writer->Update();
}

} // namespace


namespace
{
/** Little-endian integers of a byte buffer. */
std::uint32_t
LittleEndianAt(const std::vector<unsigned char> & bytes, std::size_t at, unsigned int size)
{
  std::uint32_t value = 0;
  for (unsigned int k = size; k-- > 0;)
  {
    value = (value << 8) | bytes[at + k];
  }
  return value;
}

/** The element walk of CheckDicomFileIsWhole(). */
void
CheckDicomElements(const std::string & path)
{
  std::ifstream                    stream(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (bytes.size() < 132 || std::string(bytes.begin() + 128, bytes.begin() + 132) != "DICM")
  {
    return;
  }
  const auto damaged = [&](const std::string & what) {
    Fail("the DICOM file " + path + " is damaged (" + what + "); remove or replace it");
  };
  // Element by element (explicit VR little endian for the meta group and, unless the transfer
  // syntax says implicit, the data set); items of undefined length are entered, not skipped.
  static const std::string longVRs[] = { "OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV" };
  std::string              transferSyntax;
  std::size_t              at = 132;
  while (at < bytes.size())
  {
    if (at + 8 > bytes.size())
    {
      damaged("it ends inside an element's header at byte " + std::to_string(at));
    }
    const std::uint32_t group = LittleEndianAt(bytes, at, 2);
    const std::uint32_t element = LittleEndianAt(bytes, at + 2, 2);
    if (group != 2 && transferSyntax.empty())
    {
      damaged("it has no transfer syntax in its file meta information");
    }
    if (transferSyntax.rfind("1.2.840.10008.1.2.1.99", 0) == 0 || transferSyntax == "1.2.840.10008.1.2.2")
    {
      return; // deflated or big endian: left to GDCM
    }
    std::size_t   header = 8;
    std::uint32_t length = LittleEndianAt(bytes, at + 4, 4);
    const bool    explicitVR = group == 2 || transferSyntax != "1.2.840.10008.1.2";
    if (group != 0xFFFE && explicitVR)
    {
      const std::string vr(bytes.begin() + static_cast<std::ptrdiff_t>(at + 4),
                           bytes.begin() + static_cast<std::ptrdiff_t>(at + 6));
      length = LittleEndianAt(bytes, at + 6, 2);
      if (std::find(std::begin(longVRs), std::end(longVRs), vr) != std::end(longVRs))
      {
        if (at + 12 > bytes.size())
        {
          damaged("it ends inside an element's header at byte " + std::to_string(at));
        }
        header = 12;
        length = LittleEndianAt(bytes, at + 8, 4);
      }
    }
    if (length == 0xFFFFFFFFu)
    {
      at += header; // a sequence or item of undefined length: its content follows
      continue;
    }
    if (at + header + length > bytes.size())
    {
      std::ostringstream what;
      what << "element (" << std::hex << std::uppercase << std::setfill('0') << std::setw(4) << group << ","
           << std::setw(4) << element << std::dec << ") at byte " << at << " claims " << length << " bytes, "
           << bytes.size() - at - header << " remain";
      damaged(what.str());
    }
    if (group == 2 && element == 0x10)
    {
      transferSyntax.assign(bytes.begin() + static_cast<std::ptrdiff_t>(at + header),
                            bytes.begin() + static_cast<std::ptrdiff_t>(at + header + length));
      transferSyntax.erase(transferSyntax.find_last_not_of(std::string("\0 ", 2)) + 1);
    }
    at += header + length;
  }
  if (transferSyntax.empty())
  {
    damaged("it has no file meta information after its preamble");
  }
}
} // namespace

void
CheckDicomFileIsWhole(const std::string & path)
{
  std::ifstream stream(path, std::ios::binary);
  char          head[132] = {};
  stream.read(head, sizeof(head));
  if (static_cast<std::size_t>(stream.gcount()) == sizeof(head) && std::string(head + 128, 4) == "DICM")
  {
    CheckDicomElements(path);
  }
}

ImageIOBase::Pointer
ReadImageInformation(const std::string & path)
{
  if (!itksys::SystemTools::FileExists(path))
  {
    Fail("cannot read " + path + ": no such file");
  }
  // Before GDCM looks at it: it aborts the process on a DICOM file cut short.
  CheckDicomFileIsWhole(path);
  auto io = ImageIOFactory::CreateImageIO(path.c_str(), ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    Fail("cannot read " + path + ": no ITK image reader knows this file");
  }
  io->SetFileName(path);
  try
  {
    io->ReadImageInformation();
  }
  catch (const ExceptionObject & e)
  {
    // ITK's readers say "File cannot be read" with the last errno for a header they cannot parse:
    // for a file that exists, that errno is stale ("No such file or directory").
    const std::string reason = e.GetDescription();
    Fail("cannot read " + path + ": " +
         (reason.find("File cannot be read") != std::string::npos
            ? std::string(io->GetNameOfClass()) + " cannot parse its header"
            : reason));
  }
  CheckGridOfHeader(*io, path);
  return io;
}


void
CheckVolumeOutput(const std::string & path)
{
  if (!IsDicomDirectoryPath(path))
  {
    return;
  }
  std::string directory = path;
  while (directory.size() > 1 && directory.back() == '/')
  {
    directory.pop_back();
  }
  if (!itksys::SystemTools::FileExists(directory))
  {
    return;
  }
  if (!itksys::SystemTools::FileIsDirectory(directory))
  {
    Fail(directory + " exists and is a file; a DICOM series needs a new directory");
  }
  itksys::Directory listing;
  listing.Load(directory);
  if (listing.GetNumberOfFiles() > 2)
  {
    Fail(directory + " exists and is not empty; give a new directory for the series");
  }
}

bool
IsDicomDirectoryPath(const std::string & path)
{
  return !path.empty() && (path.back() == '/' || itksys::SystemTools::FileIsDirectory(path) ||
                           itksys::SystemTools::GetFilenameLastExtension(path).empty());
}

std::string
NewDicomUid()
{
  // GDCM's generator: its root and an RFC 4122 UUID from the system's random source, so that two
  // runs cannot repeat each other's UIDs (a generator seeded with 32 bits has only 2^32 sequences).
  gdcm::UIDGenerator generator;
  return generator.Generate();
}

VolumeFile
ReadVolume(const std::string & path)
{
  if (itksys::SystemTools::FileIsDirectory(path))
  {
    return ReadDicomSeries(path);
  }
  const auto io = ReadImageInformation(path);
  if (io->GetNumberOfDimensions() < 3 || (io->GetNumberOfDimensions() == 3 && io->GetDimensions(2) < 2))
  {
    Fail(path + " is a 2D image (one slice); slice interpolation needs a volume");
  }
  const auto reader = ImageFileReader<VolumeType>::New();
  reader->SetFileName(path);
  reader->Update();
  // Grey interpolation would refuse it naming a slice's pixel; labels would cast it to any label.
  for (ImageRegionConstIteratorWithIndex<VolumeType> it(reader->GetOutput(), reader->GetOutput()->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
  {
    if (!std::isfinite(it.Get()))
    {
      std::ostringstream message;
      message << path << " has a voxel that is not finite (" << it.Get() << ") at " << it.GetIndex();
      Fail(message.str());
    }
  }
  VolumeFile result;
  result.Image = reader->GetOutput();
  result.Component = io->GetComponentType();
  return result;
}

namespace
{
/** Writes a DICOM series into a sibling folder first, then puts it in place of the folder `path`. */
void
WriteDicomDirectory(const VolumeType * volume, const std::string & path, IOComponentEnum component,
                    const MetaDataDictionary & tags, const std::vector<bool> & acquired)
{
  using Component = IOComponentEnum;
  CheckVolumeOutput(path);
  std::string directory = path;
  while (directory.size() > 1 && directory.back() == '/')
  {
    directory.pop_back();
  }
  const std::string partial = directory + ".uos-partial";
  itksys::SystemTools::RemoveADirectory(partial);
  if (!itksys::SystemTools::MakeDirectory(partial))
  {
    Fail("cannot create " + partial);
  }
  try
  {
    if (component == Component::UCHAR)
    {
      WriteDicomSeries<unsigned char>(volume, partial, tags, acquired);
    }
    else if (component == Component::USHORT)
    {
      WriteDicomSeries<unsigned short>(volume, partial, tags, acquired);
    }
    else
    {
      WriteDicomSeries<short>(volume, partial, tags, acquired);
    }
  }
  catch (...)
  {
    itksys::SystemTools::RemoveADirectory(partial);
    throw;
  }
  itksys::SystemTools::RemoveADirectory(directory);
  if (std::rename(partial.c_str(), directory.c_str()) != 0)
  {
    Fail("cannot rename " + partial + " to " + directory);
  }
}

/** Writes one image file (or a header and data pair, in place) under a temporary name first. */
void
WriteImageFileSafely(const VolumeType * volume, const std::string & path, IOComponentEnum component)
{
  using Component = IOComponentEnum;
  const std::string extension = itksys::SystemTools::GetFilenameLastExtension(path);
  const bool        twoFiles = extension == ".mhd" || extension == ".hdr";
  const std::string target = twoFiles ? path
                                      : itksys::SystemTools::GetFilenamePath(path) +
                                          (itksys::SystemTools::GetFilenamePath(path).empty() ? "" : "/") +
                                          ".uos-partial-" + itksys::SystemTools::GetFilenameName(path);
  try
  {
    switch (component)
    {
      case Component::UCHAR:
        WriteImageFile<unsigned char>(volume, target);
        break;
      case Component::SHORT:
        WriteImageFile<short>(volume, target);
        break;
      case Component::USHORT:
        WriteImageFile<unsigned short>(volume, target);
        break;
      default:
        WriteImageFile<float>(volume, target);
    }
  }
  catch (...)
  {
    if (!twoFiles)
    {
      std::remove(target.c_str());
    }
    throw;
  }
  if (!twoFiles && std::rename(target.c_str(), path.c_str()) != 0)
  {
    std::remove(target.c_str());
    Fail("cannot rename " + target + " to " + path);
  }
}
} // namespace

void
WriteVolume(const VolumeType * volume, const std::string & path, IOComponentEnum component,
            const MetaDataDictionary & tags, const std::vector<bool> & acquired)
{
  if (IsDicomDirectoryPath(path))
  {
    WriteDicomDirectory(volume, path, component, tags, acquired);
  }
  else
  {
    WriteImageFileSafely(volume, path, component);
  }
}

} // namespace UnionOfSpheresVolumeIO
} // namespace itk
