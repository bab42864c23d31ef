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
#ifndef uosVolumes_h
#define uosVolumes_h

// Volumes in and out of uos slices and uos evaluate: image files and DICOM series directories.

#include "itkImage.h"
#include "itkImageIOBase.h"
#include "itkMetaDataDictionary.h"

#include <string>
#include <vector>

namespace uos
{

using Volume = itk::Image<float, 3>;

/** A volume as read: voxels as float, the file's pixel component type, and, for a DICOM series,
 * the tags of its first slice. */
struct VolumeFile
{
  Volume::Pointer         Image{};
  itk::IOComponentEnum    Component{ itk::IOComponentEnum::FLOAT };
  bool                    FromDicom{ false };
  itk::MetaDataDictionary Tags{};
  /** DICOM: the slices' files in the order read (by position along the slice normal). */
  std::vector<std::string> Files{};
};

/** Reads a 3D image file, or a DICOM series directory (one series, ordered by slice position).
 * Throws std::runtime_error for a 2D image, a directory with no or several series, or a series with
 * a missing slice (a gap of more than 1.5 times the usual spacing) or uneven spacing. */
VolumeFile
ReadVolume(const std::string & path);

/** Writes a volume with the pixel type of `component` (values rounded and clamped): a DICOM series
 * when `path` names a directory (ends with '/' or has no extension), any ITK image file otherwise.
 * DICOM slices carry ImagePositionPatient, ImageOrientationPatient, PixelSpacing, InstanceNumber,
 * SliceThickness and SpacingBetweenSlices of the new grid, new Series and SOP Instance UIDs, and
 * the patient and study tags of `tags` (a DICOM source's first slice), or new ones, and a new
 * SeriesNumber (the source's + 1000). Slice k with acquired[k] (every slice when `acquired` is
 * empty: a plain conversion) keeps the source's ImageType (or ORIGINAL\PRIMARY); every other slice
 * is marked DERIVED\SECONDARY with a DerivationDescription.
 * A CT's RescaleType is HU. Everything is
 * written under a temporary name first and renamed at the end, so a failure leaves nothing
 * half-written. Throws std::runtime_error when `path` exists as a non-empty directory. */
void
WriteVolume(const Volume * volume, const std::string & path, itk::IOComponentEnum component,
            const itk::MetaDataDictionary & tags, const std::vector<bool> & acquired = {});

/** Throws std::runtime_error when WriteVolume() would refuse `path`: a DICOM series directory
 * that exists as a file or is not empty (checked before the work, and again when writing). */
void
CheckVolumeOutput(const std::string & path);

/** Whether WriteVolume() writes `path` as a DICOM series directory. */
bool
IsDicomDirectoryPath(const std::string & path);

/** Throws std::runtime_error, naming the file, unless a DICOM Part 10 file (the "DICM" prefix at
 * byte 128) holds its file meta information and every byte its elements claim: GDCM aborts the
 * process on a file cut short instead of failing. Files without the prefix are left alone (a
 * series reader skips what is not DICOM). */
void
CheckDicomFileIsWhole(const std::string & path);

/** The image information of an image file (not a DICOM directory), after checks that ITK's
 * readers leave out: the file exists, has at most three dimensions (a fourth of size 1 is
 * allowed), a positive finite voxel size and an orthonormal direction, and holds every byte of
 * pixels its header claims (NIfTI, MetaImage and any gzip-compressed file; ITK would zero-fill a
 * file cut short). Throws std::runtime_error naming the file and what is wrong. */
itk::ImageIOBase::Pointer
CheckImageFile(const std::string & path);

/** A new DICOM UID under the 2.25 root (random). */
std::string
NewDicomUid();

} // namespace uos

#endif
