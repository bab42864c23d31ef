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
#ifndef uosFileChecks_h
#define uosFileChecks_h

#include "itkImageIOBase.h"
#include "itkUnionOfSpheresVolumeIO.h"

#include <string>

/** The checks uos makes of an image file before ITK's readers see it: the bytes its format's
 * structure claims, which ITK's readers trust (some abort the process on a file cut short, others
 * fill what is missing with zeros), and the geometry its header holds, which some take as 1 mm
 * when it is not finite. */
namespace uos
{
namespace VolumeIO = itk::UnionOfSpheresVolumeIO;

/** Throws ExceptionObject, naming the file, unless a DICOM, PNG or JPEG file (known by its first
 * bytes, whatever its name) holds every byte its structure claims: a DICOM Part 10 file its
 * elements (VolumeIO::CheckDicomFileIsWhole()), a PNG file its chunks up to IEND, a JPEG file its
 * segments and an end-of-image marker. libpng aborts the process on a PNG cut in its header, and
 * ITK's JPEG reader crashes on a JPEG of a few bytes (and reads one cut in its image data without a
 * word). Other files are left alone. */
void
CheckImageFileIsWhole(const std::string & path);

/** The image information of an image file (not a DICOM directory), after checks that ITK's
 * readers leave out: the file is whole (CheckImageFileIsWhole()), its header's geometry is finite
 * (NRRD, MetaImage and NIfTI headers, read as text or bytes), VolumeIO::ReadImageInformation()'s
 * checks, and it holds every byte of pixels its header claims (NIfTI, MetaImage, VTK and any
 * gzip-compressed file; ITK would zero-fill a file cut short). Throws ExceptionObject naming the
 * file and what is wrong. */
itk::ImageIOBase::Pointer
CheckImageFile(const std::string & path);

} // namespace uos

#endif
