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
// The checks uos makes of image files before ITK's readers see them (uosFileChecks.h).

#include "uosFileChecks.h"
#include "itkImageFileReader.h" // registers the image IO this program reads with (ITK_USE_FILE)
#include "itkUnionOfSpheresTestHelpers.h"
#include "itksys/SystemTools.hxx"

#include <gtest/gtest.h>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace
{
namespace VolumeIO = itk::UnionOfSpheresVolumeIO;

std::string
ScratchDirectory(const std::string & name)
{
  const std::string directory = itksys::SystemTools::GetCurrentWorkingDirectory() + "/uos-file-checks-test/" + name;
  itksys::SystemTools::RemoveADirectory(directory);
  itksys::SystemTools::MakeDirectory(directory);
  return directory;
}

/** A volume file as uos reads it: checked, then read. */
VolumeIO::VolumeFile
ReadChecked(const std::string & path)
{
  uos::CheckImageFile(path);
  return VolumeIO::ReadVolume(path);
}

/** A 4 x 4 x 3 NIfTI-1 file of voxels all `value`: float32, or int16 when `asShort`, with voxel size
 * (voxelSize, 1, 2) and scl_slope and scl_inter as given. */
void
WriteSmallNifti(const std::string & path, bool asShort, float value, float voxelSize, float slope = 0.0f,
                float intercept = 0.0f)
{
  char               header[352] = {};
  const std::int32_t headerSize = 348;
  std::memcpy(header, &headerSize, sizeof(headerSize));
  const std::int16_t dimensions[8] = { 3, 4, 4, 3, 1, 1, 1, 1 };
  std::memcpy(header + 40, dimensions, sizeof(dimensions));
  // datatype and bits per voxel: INT16 or FLOAT32
  const std::int16_t type[2] = { static_cast<std::int16_t>(asShort ? 4 : 16),
                                 static_cast<std::int16_t>(asShort ? 16 : 32) };
  std::memcpy(header + 70, type, sizeof(type));
  const float pixdim[8] = { 1.0f, voxelSize, 1.0f, 2.0f, 1.0f, 1.0f, 1.0f, 1.0f };
  std::memcpy(header + 76, pixdim, sizeof(pixdim));
  const float dataOffset = 352.0f;
  std::memcpy(header + 108, &dataOffset, sizeof(dataOffset));
  std::memcpy(header + 112, &slope, sizeof(slope));
  std::memcpy(header + 116, &intercept, sizeof(intercept));
  std::memcpy(header + 344, "n+1", 4);
  std::ofstream file(path, std::ios::binary);
  file.write(header, sizeof(header));
  constexpr std::size_t voxels = 4 * 4 * 3;
  if (asShort)
  {
    const std::vector<std::int16_t> pixels(voxels, static_cast<std::int16_t>(value));
    file.write(reinterpret_cast<const char *>(pixels.data()), static_cast<std::streamsize>(voxels * 2));
    return;
  }
  const std::vector<float> pixels(voxels, value);
  file.write(reinterpret_cast<const char *>(pixels.data()), static_cast<std::streamsize>(voxels * 4));
}

} // namespace

TEST(UosFileChecks, NiftiVoxelSizeThatIsNotFiniteIsRefused)
{
  // ITK's NIfTI reader takes a pixdim of nan, inf or 0 as 1 mm; the volume is refused instead.
  const std::string directory = ScratchDirectory("nifti-voxel-size");
  WriteSmallNifti(directory + "/good.nii", false, 7.0f, 0.5f);
  EXPECT_DOUBLE_EQ(ReadChecked(directory + "/good.nii").Image->GetSpacing()[0], 0.5);
  for (const float voxelSize :
       { std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 0.0f })
  {
    const std::string path = directory + "/bad.nii";
    WriteSmallNifti(path, false, 7.0f, voxelSize);
    UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(ReadChecked(path)); },
                                                                path + " has a voxel size of " +
                                                                  (voxelSize == 0.0f       ? "0"
                                                                   : std::isnan(voxelSize) ? "nan"
                                                                                           : "inf") +
                                                                  " along axis 0 in its header (pixdim)");
  }
}

TEST(UosFileChecks, ScaledNiftiIsReadByItsOwnDatatype)
{
  // int16 voxels of 7 with scl_slope 2 (ITK reads them as floats, 14): a whole file, not one cut short.
  const std::string directory = ScratchDirectory("nifti-scaled");
  WriteSmallNifti(directory + "/scaled.nii", true, 7.0f, 1.0f, 2.0f, 0.0f);
  const VolumeIO::VolumeFile scaled = ReadChecked(directory + "/scaled.nii");
  EXPECT_FLOAT_EQ(scaled.Image->GetPixel({ { 1, 2, 1 } }), 14.0f);
  WriteSmallNifti(directory + "/intercept.nii", true, 7.0f, 1.0f, 0.0f, 5.0f);
  EXPECT_NO_THROW(static_cast<void>(ReadChecked(directory + "/intercept.nii")));
  // Cut short in its own datatype, it is still refused.
  itksys::SystemTools::CopyFileAlways(directory + "/scaled.nii", directory + "/cut.nii");
  std::filesystem::resize_file(directory + "/cut.nii", 352 + 2 * 40);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(ReadChecked(directory + "/cut.nii")); }, "is cut short");
}
