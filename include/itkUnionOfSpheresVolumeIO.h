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
#ifndef itkUnionOfSpheresVolumeIO_h
#define itkUnionOfSpheresVolumeIO_h

#include "itkImage.h"
#include "itkImageIOBase.h"
#include "itkMetaDataDictionary.h"
#include "UnionOfSpheresExport.h"

#include <string>
#include <vector>

namespace itk
{
/** \brief Volumes in and out of slice interpolation: image files and DICOM series directories,
 * read with the checks of their geometry and DICOM bytes that ITK's readers leave out, and written
 * so that a failure destroys nothing.
 *
 * What UnionOfSpheresSliceInterpolationImageFilter needs around it to take a CT or MR series and
 * give a new one: a DICOM directory read as one volume in slice-position order (refusing several
 * series, a missing slice or uneven spacing), and the interpolated volume written back as a new
 * series whose made slices say they are derived. Damaged DICOM files (GDCM aborts the process on
 * some), non-finite voxel sizes, skewed directions and non-finite voxels are refused with an
 * ExceptionObject that names the file and what is wrong. The byte-level checks of other formats
 * (PNG, JPEG, NIfTI, MetaImage, gzip) are the `uos` application's (apps/uos/uosFileChecks.h).
 *
 * Reading uses ITK's image IO factories: a program registers them as usual (ITK's
 * `ITK_IO_FACTORY_REGISTER_MANAGER`, set by `include(${ITK_USE_FILE})`).
 * \ingroup UnionOfSpheres
 */
namespace UnionOfSpheresVolumeIO
{

/** The volumes read and written: voxels as float, whatever the file stores. */
using VolumeType = Image<float, 3>;

/** A volume as read: voxels as float, the file's pixel component type, and, for a DICOM series,
 * the tags of its first slice. */
struct VolumeFile
{
  /** The voxels. */
  VolumeType::Pointer Image{};
  /** The pixel component type the file stores (WriteVolume() writes it back so). */
  IOComponentEnum Component{ IOComponentEnum::FLOAT };
  /** Whether it was read from a DICOM series directory. */
  bool FromDicom{ false };
  /** DICOM: the tags of the first slice; otherwise empty. */
  MetaDataDictionary Tags{};
  /** DICOM: the slices' files in the order read (by position along the slice normal). */
  std::vector<std::string> Files{};
};

/** Reads a 3D image file (after ReadImageInformation()'s checks), or a DICOM series directory
 * (one series, ordered by slice position, each file checked by CheckDicomFileIsWhole()). Throws
 * ExceptionObject for a 2D image, a voxel that is not finite, a directory with no or several
 * series, or a series with a missing slice (a gap of more than 1.5 times the usual spacing) or
 * uneven spacing. */
UnionOfSpheres_EXPORT VolumeFile
ReadVolume(const std::string & path);

/** Writes a volume with the pixel type of `component` (values rounded and clamped): a DICOM series
 * when `path` names a directory (ends with '/' or has no extension), any ITK image file otherwise.
 * DICOM slices carry ImagePositionPatient, ImageOrientationPatient, PixelSpacing, InstanceNumber,
 * SliceThickness and SpacingBetweenSlices of the new grid, new Series and SOP Instance UIDs, and
 * the patient and study tags of `tags` (a DICOM source's first slice), or new ones, and a new
 * SeriesNumber (the source's + 1000). Slice k with acquired[k] (every slice when `acquired` is
 * empty: a plain conversion) keeps the source's ImageType (or ORIGINAL\\PRIMARY); every other slice
 * is marked DERIVED\\SECONDARY with a DerivationDescription and a Source Image Sequence that names
 * the acquired slices on either side of it (their instances in the new series).
 * A CT's RescaleType is HU. Everything is
 * written under a temporary name first and renamed at the end, so a failure leaves nothing
 * half-written. Throws ExceptionObject when `path` exists as a non-empty directory. */
UnionOfSpheres_EXPORT void
WriteVolume(const VolumeType * volume, const std::string & path, IOComponentEnum component,
            const MetaDataDictionary & tags, const std::vector<bool> & acquired = {});

/** Throws ExceptionObject when WriteVolume() would refuse `path`: a DICOM series directory
 * that exists as a file or is not empty (checked before the work, and again when writing). */
UnionOfSpheres_EXPORT void
CheckVolumeOutput(const std::string & path);

/** Whether WriteVolume() writes `path` as a DICOM series directory. */
UnionOfSpheres_EXPORT bool
IsDicomDirectoryPath(const std::string & path);

/** Throws ExceptionObject, naming the file, unless a DICOM Part 10 file (the "DICM" prefix at
 * byte 128, whatever its name) holds its file meta information and every element it claims: GDCM
 * aborts the process on a DICOM file cut short. Other files are left alone. */
UnionOfSpheres_EXPORT void
CheckDicomFileIsWhole(const std::string & path);

/** The image information of an image file as ITK's image IO reads it, after checks that ITK's
 * readers leave out: the file exists, a DICOM file is whole (CheckDicomFileIsWhole()), the header
 * parses, the image has at most three dimensions (a fourth of size 1 is allowed), a positive
 * finite voxel size and an orthonormal direction. Throws ExceptionObject naming the file and what
 * is wrong. */
UnionOfSpheres_EXPORT ImageIOBase::Pointer
                      ReadImageInformation(const std::string & path);

/** A new DICOM UID: GDCM's root and a random (RFC 4122) UUID, from GDCM's generator. */
UnionOfSpheres_EXPORT std::string
                      NewDicomUid();

} // namespace UnionOfSpheresVolumeIO
} // namespace itk

#endif
