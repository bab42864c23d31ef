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
// Volumes through uos slices' I/O: DICOM series round trips, ordering, and bad series.

#include "itkExtractImageFilter.h"
#include "itkGDCMImageIO.h"
#include "itkImageRegionConstIterator.h"
#include "itkMetaDataObject.h"
#include "itkUnionOfSpheresSliceInterpolationImageFilter.h"
#include "itksys/SystemTools.hxx"
#include "gdcmReader.h"
#include "gdcmSequenceOfItems.h"
#include "gdcmUIDGenerator.h"
#include "itkUnionOfSpheresVolumeIO.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <fstream>
#include <iterator>
#include <set>
#include <vector>

namespace
{
namespace VolumeIO = itk::UnionOfSpheresVolumeIO;
const std::string Input = UnionOfSpheres_TEST_INPUT;

std::string
ScratchDirectory(const std::string & name)
{
  const std::string directory = itksys::SystemTools::GetCurrentWorkingDirectory() + "/uos-volumes-test/" + name;
  itksys::SystemTools::RemoveADirectory(directory);
  itksys::SystemTools::MakeDirectory(itksys::SystemTools::GetFilenamePath(directory));
  return directory;
}

std::string
Tag(const itk::MetaDataDictionary & tags, const std::string & key)
{
  std::string value;
  itk::ExposeMetaData<std::string>(tags, key, value);
  return value;
}

/** A DICOM value without the NUL or space that pads it to an even length. */
std::string
Unpadded(std::string value)
{
  value.erase(value.find_last_not_of(std::string("\0 ", 2)) + 1);
  return value;
}

/** The SOP Instance UIDs of a DICOM file's Source Image Sequence (0008,2112), read with GDCM (ITK's
 * GDCMImageIO skips sequences). */
std::vector<std::string>
SourceImages(const std::string & file)
{
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  EXPECT_TRUE(reader.Read()) << file;
  std::vector<std::string> instances;
  const gdcm::DataSet &    dataSet = reader.GetFile().GetDataSet();
  const gdcm::Tag          sourceImageSequence(0x0008, 0x2112);
  if (!dataSet.FindDataElement(sourceImageSequence))
  {
    return instances;
  }
  const auto sequence = dataSet.GetDataElement(sourceImageSequence).GetValueAsSQ();
  for (gdcm::SequenceOfItems::SizeType i = 1; sequence && i <= sequence->GetNumberOfItems(); ++i)
  {
    const gdcm::DataSet &   item = sequence->GetItem(i).GetNestedDataSet();
    const gdcm::ByteValue * uid = item.GetDataElement(gdcm::Tag(0x0008, 0x1155)).GetByteValue();
    instances.push_back(uid ? Unpadded(std::string(uid->GetPointer(), uid->GetLength())) : std::string());
  }
  return instances;
}

void
ExpectSameGrid(const VolumeIO::VolumeType * a, const VolumeIO::VolumeType * b)
{
  EXPECT_EQ(a->GetLargestPossibleRegion().GetSize(), b->GetLargestPossibleRegion().GetSize());
  for (unsigned int d = 0; d < 3; ++d)
  {
    EXPECT_NEAR(a->GetOrigin()[d], b->GetOrigin()[d], 1e-3);
    EXPECT_NEAR(a->GetSpacing()[d], b->GetSpacing()[d], 1e-3);
    for (unsigned int e = 0; e < 3; ++e)
    {
      EXPECT_NEAR(a->GetDirection()[d][e], b->GetDirection()[d][e], 1e-6);
    }
  }
}

/** Every file's own ImagePositionPatient against the volume's slice origins. */
void
ExpectSlicePositions(const VolumeIO::VolumeFile & read, const VolumeIO::VolumeType * expected)
{
  ASSERT_EQ(read.Files.size(), expected->GetLargestPossibleRegion().GetSize(2));
  for (std::size_t k = 0; k < read.Files.size(); ++k)
  {
    const auto io = itk::GDCMImageIO::New();
    io->SetFileName(read.Files[k]);
    io->ReadImageInformation();
    VolumeIO::VolumeType::PointType position;
    expected->TransformIndexToPhysicalPoint({ { 0, 0, static_cast<itk::IndexValueType>(k) } }, position);
    for (unsigned int d = 0; d < 3; ++d)
    {
      EXPECT_NEAR(io->GetOrigin(d), position[d], 1e-3) << "slice " << k;
    }
  }
}


} // namespace

TEST(UnionOfSpheresVolumes, DicomSeriesRoundTripThroughUpsampling)
{
  // Six slices of the T1 volume as a DICOM series with patient and study tags.
  const VolumeIO::VolumeFile t1 = VolumeIO::ReadVolume(Input + "/KmeansTest_T1UCharRaw.nii.gz");
  auto                       region = t1.Image->GetLargestPossibleRegion();
  region.SetIndex(2, 28);
  region.SetSize(2, 6);
  auto crop = itk::ExtractImageFilter<VolumeIO::VolumeType, VolumeIO::VolumeType>::New();
  crop->SetInput(t1.Image);
  crop->SetExtractionRegion(region);
  crop->SetDirectionCollapseToIdentity();
  crop->Update();
  const VolumeIO::VolumeType * original = crop->GetOutput();
  itk::MetaDataDictionary      tags;
  itk::EncapsulateMetaData<std::string>(tags, "0010|0010", "Test^Patient");
  itk::EncapsulateMetaData<std::string>(tags, "0010|0020", "UOS-0001");
  itk::EncapsulateMetaData<std::string>(tags, "0020|000d", "1.2.826.0.1.3680043.2.1125.1");
  itk::EncapsulateMetaData<std::string>(tags, "0008|0020", "20261213");
  const std::string first = ScratchDirectory("t1-series");
  VolumeIO::WriteVolume(original, first + "/", itk::IOComponentEnum::SHORT, tags);

  const VolumeIO::VolumeFile series = VolumeIO::ReadVolume(first);
  ASSERT_TRUE(series.FromDicom);
  ExpectSameGrid(original, series.Image);
  ExpectSlicePositions(series, original);
  itk::ImageRegionConstIterator<VolumeIO::VolumeType> a(original, original->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<VolumeIO::VolumeType> b(series.Image, series.Image->GetLargestPossibleRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    ASSERT_EQ(a.Get(), b.Get());
  }

  auto filter = itk::UnionOfSpheresSliceInterpolationImageFilter<VolumeIO::VolumeType>::New();
  filter->SetInput(series.Image);
  filter->SetNumberOfIntermediateSlices(1);
  filter->Update();
  const std::string second = ScratchDirectory("t1-upsampled");
  std::vector<bool> acquired(11, false);
  for (std::size_t k = 0; k < acquired.size(); k += 2)
  {
    acquired[k] = true;
  }
  VolumeIO::WriteVolume(filter->GetOutput(), second, series.Component, series.Tags, acquired);
  EXPECT_FALSE(itksys::SystemTools::FileExists(second + ".uos-partial"));

  const VolumeIO::VolumeFile upsampled = VolumeIO::ReadVolume(second);
  ExpectSameGrid(filter->GetOutput(), upsampled.Image);
  EXPECT_NEAR(upsampled.Image->GetSpacing()[2], 1.5, 1e-3);
  ExpectSlicePositions(upsampled, filter->GetOutput());
  for (const char * kept : { "0010|0010", "0010|0020", "0020|000d", "0008|0020" })
  {
    EXPECT_EQ(Tag(upsampled.Tags, kept), Tag(tags, kept)) << kept;
  }
  EXPECT_NE(Tag(upsampled.Tags, "0020|000e"), Tag(series.Tags, "0020|000e"));
  // Acquired slices keep their type; made ones say DERIVED\SECONDARY and how they were made.
  ASSERT_EQ(upsampled.Files.size(), 11u);
  std::vector<std::string> instances;
  for (std::size_t k = 0; k < upsampled.Files.size(); ++k)
  {
    const auto io = itk::GDCMImageIO::New();
    io->SetFileName(upsampled.Files[k]);
    io->ReadImageInformation();
    const std::string type = Tag(io->GetMetaDataDictionary(), "0008|0008");
    const std::string derivation = Tag(io->GetMetaDataDictionary(), "0008|2111");
    EXPECT_EQ(type.rfind(k % 2 == 0 ? "ORIGINAL\\PRIMARY" : "DERIVED\\SECONDARY", 0), 0u) << k << ": " << type;
    EXPECT_EQ(derivation.empty(), k % 2 == 0) << k << ": " << derivation;
    EXPECT_NE(Tag(io->GetMetaDataDictionary(), "0020|0011"), Tag(series.Tags, "0020|0011")) << k;
    instances.push_back(Unpadded(Tag(io->GetMetaDataDictionary(), "0008|0018")));
  }
  // Each made slice names the acquired ones on either side as its Source Image Sequence.
  for (std::size_t k = 1; k < upsampled.Files.size(); k += 2)
  {
    EXPECT_EQ(SourceImages(upsampled.Files[k]), (std::vector<std::string>{ instances[k - 1], instances[k + 1] })) << k;
  }
  EXPECT_TRUE(SourceImages(upsampled.Files[0]).empty());
  EXPECT_EQ(std::stod(Tag(upsampled.Tags, "0018|0088")), 1.5);
  // Writing over a non-empty directory is refused and leaves it alone.
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(VolumeIO::WriteVolume(filter->GetOutput(), second, series.Component, series.Tags)); },
    "exists and is not empty");
  EXPECT_EQ(VolumeIO::ReadVolume(second).Files.size(), 11u);
}

TEST(UnionOfSpheresVolumes, CTSlicesReadInPositionOrder)
{
  const VolumeIO::VolumeFile ct = VolumeIO::ReadVolume(Input + "/CT5N");
  ASSERT_EQ(ct.Image->GetLargestPossibleRegion().GetSize(), (VolumeIO::VolumeType::SizeType{ { 16, 16, 5 } }));
  EXPECT_NEAR(ct.Image->GetSpacing()[2], 2.5, 1e-3);
  // Positions along the slice normal grow by one spacing per slice, in the order read.
  const auto normal = ct.Image->GetDirection().GetVnlMatrix().get_column(2);
  double     previous = 0;
  for (std::size_t k = 0; k < ct.Files.size(); ++k)
  {
    const auto io = itk::GDCMImageIO::New();
    io->SetFileName(ct.Files[k]);
    io->ReadImageInformation();
    const double along = normal[0] * io->GetOrigin(0) + normal[1] * io->GetOrigin(1) + normal[2] * io->GetOrigin(2);
    std::cout << itksys::SystemTools::GetFilenameName(ct.Files[k]) << " at " << along << " mm" << std::endl;
    if (k > 0)
    {
      EXPECT_NEAR(along - previous, 2.5, 1e-3);
    }
    previous = along;
  }
}

TEST(UnionOfSpheresVolumes, BadSeriesAndImagesThrow)
{
  const auto files = VolumeIO::ReadVolume(Input + "/CT5N").Files;
  // A missing slice: the middle file left out.
  const std::string gap = ScratchDirectory("missing-slice");
  itksys::SystemTools::MakeDirectory(gap);
  for (std::size_t k = 0; k < files.size(); ++k)
  {
    if (k != 2)
    {
      itksys::SystemTools::CopyAFile(files[k], gap);
    }
  }
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(VolumeIO::ReadVolume(gap)); },
                                                              "the series has a missing slice");
  // A slice twice: a copy of the first file, which the reader's order puts anywhere.
  const std::string twice = ScratchDirectory("slice-twice");
  itksys::SystemTools::MakeDirectory(twice);
  for (const auto & file : files)
  {
    itksys::SystemTools::CopyAFile(file, twice);
  }
  itksys::SystemTools::CopyFileAlways(files.front(), twice + "/copy");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(VolumeIO::ReadVolume(twice)); },
                                                              "the series has two slices at one position");
  // Two series in one directory.
  const std::string mixed = ScratchDirectory("mixed");
  itksys::SystemTools::MakeDirectory(mixed);
  for (const auto & file : files)
  {
    itksys::SystemTools::CopyAFile(file, mixed);
  }
  const VolumeIO::VolumeFile t1 = VolumeIO::ReadVolume(Input + "/KmeansTest_T1UCharRaw.nii.gz");
  const std::string          other = ScratchDirectory("other");
  VolumeIO::WriteVolume(t1.Image, other, itk::IOComponentEnum::SHORT, itk::MetaDataDictionary());
  itksys::SystemTools::CopyAFile(other + "/IM00001.dcm", mixed);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(VolumeIO::ReadVolume(mixed)); },
                                                              "DICOM series; give a directory with one");
  // Empty directory, a 2D image, a missing file.
  const std::string empty = ScratchDirectory("empty");
  itksys::SystemTools::MakeDirectory(empty);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(VolumeIO::ReadVolume(empty)); },
                                                              "no DICOM series in");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(VolumeIO::ReadVolume(Input + "/FatMRISlice.png")); }, "is a 2D image (one slice)");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(VolumeIO::ReadVolume(Input + "/no-such-volume.nii.gz")); }, "no such file");
}

TEST(UnionOfSpheresVolumes, DamagedDicomFilesAreNamedInsteadOfAborting)
{
  // GDCM aborts the process on a DICOM file cut short; the reader names the file instead.
  const auto files = VolumeIO::ReadVolume(Input + "/CT5N").Files;
  for (const std::size_t keep : { std::size_t{ 132 }, std::size_t{ 0 }, std::size_t{ 1 } })
  {
    const std::string directory = ScratchDirectory("cut-" + std::to_string(keep));
    itksys::SystemTools::MakeDirectory(directory);
    for (const auto & file : files)
    {
      itksys::SystemTools::CopyAFile(file, directory);
    }
    const std::string victim = directory + "/" + itksys::SystemTools::GetFilenameName(files[1]);
    std::ifstream     in(victim, std::ios::binary);
    std::string       bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    // 132: the preamble alone; 0: cut in half; 1: the last byte of the pixel data gone.
    bytes.resize(keep == 132 ? 132 : keep == 0 ? bytes.size() / 2 : bytes.size() - 1);
    std::ofstream(victim, std::ios::binary | std::ios::trunc) << bytes;
    try
    {
      VolumeIO::ReadVolume(directory);
      FAIL() << "a damaged file was read (" << bytes.size() << " bytes kept)";
    }
    catch (const itk::ExceptionObject & e)
    {
      EXPECT_NE(std::string(e.what()).find(victim), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
      std::cout << e.what() << std::endl;
    }
    UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
      [&] { static_cast<void>(VolumeIO::ReadVolume(victim)); }, "is damaged");
  }
}

TEST(UnionOfSpheresVolumes, NewDicomUidsAreValidAndDistinct)
{
  // Series, study and instance UIDs of a written series: valid DICOM UIDs (digits and dots, at most
  // 64 characters, GDCM's check), none repeated.
  std::set<std::string> seen;
  for (int k = 0; k < 2000; ++k)
  {
    const std::string uid = VolumeIO::NewDicomUid();
    ASSERT_LE(uid.size(), 64u) << uid;
    ASSERT_TRUE(gdcm::UIDGenerator::IsValid(uid.c_str())) << uid;
    ASSERT_TRUE(seen.insert(uid).second) << uid << " came twice";
  }
}
