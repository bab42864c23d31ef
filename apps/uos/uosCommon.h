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
#ifndef uosCommon_h
#define uosCommon_h

// Shared pieces of the uos command line: arguments, JSON output, progress, timing, memory.

#include "itkCastImageFilter.h"
#include "itkCommand.h"
#include "itkExtractImageFilter.h"
#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkProcessObject.h"
#include "itkRGBPixel.h"
#include "itkRGBToLuminanceImageFilter.h"
#include "itkUnionOfSpheresMatching.h"
#include "uosFileChecks.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace uos
{

using Volume = VolumeIO::VolumeType;

/** VolumeIO::ReadVolume() of a volume file after CheckImageFile(), or of a DICOM series directory. */
VolumeIO::VolumeFile
ReadCheckedVolume(const std::string & path);

/** An option of a command: --Name, followed by a value unless it is a flag. */
struct Option
{
  std::string Name;
  bool        IsFlag{ false };
};
/** The options a command knows, each named once; every command also takes the flags --help and
 * --json and the option --max-memory. */
using OptionTable = std::vector<Option>;
/** `table` followed by `more`. */
OptionTable
Join(OptionTable table, const OptionTable & more);

/** Command-line arguments: positionals and --name [value] options. */
class Arguments
{
public:
  /** Reads argv[first..]: a --name of a flag of `table` stands alone, every other --name takes the
   * next word. */
  Arguments(int argc, char ** argv, int first, OptionTable table);

  bool
  Has(const std::string & name) const
  {
    return m_Options.count(name) != 0;
  }
  std::string
  Get(const std::string & name, const std::string & fallback = "") const;
  double
  GetNumber(const std::string & name, double fallback) const;
  /** Option `name` as a number of at least `low`; absent, `fallback` (which may mean "automatic"
   * and lie below `low`). A smaller value throws, naming the option. */
  double
  GetNumberAtLeast(const std::string & name, double fallback, double low) const;
  /** Option `name` (`fallback` if absent) as a number in [low, high], or (low, high] when
   * `lowExcluded`; otherwise it throws, naming the option and the range. */
  double
  GetNumberInRange(const std::string & name, double fallback, double low, double high, bool lowExcluded = false) const;
  /** Option `name` (`fallback` if absent) as a whole number in [low, high], checked before any
   * cast to an integer type; otherwise it throws, naming the option and the range. */
  double
  GetWholeNumber(const std::string & name, double fallback, double low, double high) const;
  const std::vector<std::string> &
  Positionals() const
  {
    return m_Positionals;
  }
  /** Give option `name` the value `value` unless the command line set it. */
  void
  SetDefault(const std::string & name, const std::string & value)
  {
    m_Options.emplace(name, value);
  }
  /** Throws unless exactly `n` positionals were given and every option given is in the table. */
  void
  Expect(std::size_t n) const
  {
    this->Expect(n, m_Table);
  }
  /** The same with the options of `known` (a part of the table, for a command of several jobs). */
  void
  Expect(std::size_t n, const OptionTable & known) const;

private:
  OptionTable                        m_Table;
  std::vector<std::string>           m_Positionals;
  std::map<std::string, std::string> m_Options;
};

/** The most frames a morph or shape command writes, and the largest slice factor: beyond them a
 * typing slip would run for hours. */
constexpr double MaximumFrames = 10000;
/** The largest --factor and --keep. */
constexpr double MaximumSliceFactor = 64;

/** Throws std::invalid_argument unless every path of `outputs` (the empty ones ignored) can be
 * written (its directory exists and a file can be made in it) and none names one of `inputs` or
 * another output, compared as resolved paths (symbolic links followed): a command never
 * overwrites what it reads, and never fails on a bad path after writing its other outputs. */
void
CheckOutputs(const std::vector<std::string> & inputs, const std::vector<std::string> & outputs);

/** Throws std::invalid_argument if the output `path` (ignored when empty) is an existing directory:
 * checked before the work, since writing to it would fail only after it. */
void
CheckFileOutput(const std::string & path);

/** CheckFileOutput(), and throws std::invalid_argument unless an ITK image writer takes `path`'s
 * extension, so that an unknown one fails before the work and before other outputs are written. */
void
CheckImageWriter(const std::string & path);

/** Throws std::invalid_argument, before anything is allocated, if `bytes` (an estimate of the peak
 * memory of `what`) exceeds --max-memory GB (every command's option; default three quarters of
 * the machine's physical memory). */
void
CheckMemory(const Arguments & args, double bytes, const std::string & what);

/** The outputs of a command of two inputs and frames (uos morph and shapes): the frames of the
 * pattern, the third positional, for --frames, and --montage, checked by CheckOutputs() and as
 * image files (CheckImageWriter()), or only as files when the frames are not images. */
void
CheckFrameOutputs(const Arguments & args, bool framesAreImages = true);

/** The files of frames 0 .. frames - 1 of a printf pattern, and `montage` if not empty. */
std::vector<std::string>
FramePaths(const std::string & pattern, unsigned int frames, const std::string & montage);

/** One JSON object, written in insertion order. */
class Json
{
public:
  void
  Add(const std::string & key, double value);
  void
  Add(const std::string & key, const std::string & value);
  /** A nested object or array given as JSON text. */
  void
  AddRaw(const std::string & key, const std::string & json);
  /** The JSON text of the field `key`; throws std::out_of_range if there is none. */
  std::string
  Get(const std::string & key) const;
  std::string
  Str() const;
  /** The object as JSON (one line) or as `key: value` lines for people. */
  void
  Print(std::ostream & os, bool asJson) const;

private:
  struct Field
  {
    std::string Key;
    std::string Json;
    std::string Text;
  };
  std::vector<Field> m_Fields;
};

/** Seconds since construction. */
class Stopwatch
{
public:
  double
  Seconds() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_Start).count();
  }

private:
  std::chrono::steady_clock::time_point m_Start{ std::chrono::steady_clock::now() };
};

/** Shows a filter's progress events on stderr when it is a terminal (silent otherwise): a bar, the
 * percent, `describeDone(progress)` when given (such as "12/53 pairs"), the seconds elapsed and left. */
void
WatchProgress(itk::ProcessObject * filter, const std::string & label,
              const std::function<std::string(double)> & describeDone = {});

/** Peak resident memory of this process in MB since the last ResetPeakMemory(). */
double
PeakMemoryMB();
void
ResetPeakMemory();

/** Number of dimensions of an image file, from its header. */
unsigned int
ImageDimensionOf(const std::string & fileName);

/** Throws std::invalid_argument, before it is read, if an image file (checked by
 * CheckImageFile(); a directory, a DICOM series, is left to the series reader) read
 * as pixels of `bytesPerPixel` would not fit in --max-memory, its own buffer included. */
void
CheckImageFits(const Arguments & args, const std::string & fileName, double bytesPerPixel);

/** An image file, checked first (CheckImageFits()); a floating-point pixel that is not finite is
 * refused, naming the file and the pixel (the filters would name only a pixel, and of a binned
 * copy in registration). */
template <typename TImage>
typename TImage::Pointer
ReadImage(const std::string & fileName, const Arguments & args)
{
  CheckImageFits(args, fileName, sizeof(typename TImage::PixelType));
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(fileName);
  reader->Update();
  typename TImage::Pointer image = reader->GetOutput();
  if constexpr (std::is_floating_point<typename TImage::PixelType>::value)
  {
    for (itk::ImageRegionConstIteratorWithIndex<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
         ++it)
    {
      if (!std::isfinite(it.Get()))
      {
        std::ostringstream message;
        message << fileName << " has a pixel that is not finite (" << it.Get() << ") at " << it.GetIndex();
        throw std::invalid_argument(message.str());
      }
    }
  }
  return image;
}

/** Writes an image to any ITK image file (compressed where the format allows). */
template <typename TImage>
void
WriteImage(const TImage * image, const std::string & fileName)
{
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(fileName);
  writer->UseCompressionOn();
  writer->Update();
}

/** --sphericity (`fallback` if absent), checked to lie in (0, 1] before any work. */
double
SphericityOption(const Arguments & args, double fallback);

/** `defaults` with --weights wp,ws,wf,wz and --candidates K of the command line, where given. */
itk::MatchingOptions
ParseMatchingOptions(const Arguments & args, itk::MatchingOptions defaults = {});
/** The options ParseMatchingOptions() reads. */
inline const OptionTable matchingOptions{ { "weights" }, { "candidates" } };
/** The options of a grey image's union and its simplification, which uos spheres, match and morph
 * take: --height-scale, --height-offset, --invert, --sphericity, --target. */
inline const OptionTable greyUnionOptions{ { "height-scale" },
                                           { "height-offset" },
                                           { "invert", true },
                                           { "sphericity" },
                                           { "target" } };

/** The file name of frame i from a printf pattern with one integer conversion (%d, %03d, ...);
 * throws std::invalid_argument for any other pattern. */
std::string
FrameFileName(const std::string & pattern, unsigned int i);

/** Writes frames side by side, top-aligned, as one 8-bit PNG, the joint range mapped to 0..255 (below
 * a shorter frame: 0). */
void
WriteMontage(const std::vector<itk::Image<float, 2>::ConstPointer> & frames, const std::string & fileName);

/** The frame to show in the montage: a 2D frame itself, the middle slice of a 3D one across
 * `cutAxis` (2: axial in a DICOM volume, 1: coronal). */
template <typename TImage>
itk::Image<float, 2>::ConstPointer
MontageView(const TImage * frame, unsigned int cutAxis = 2)
{
  using View = itk::Image<float, 2>;
  if constexpr (std::is_same<typename TImage::PixelType, itk::RGBPixel<unsigned char>>::value)
  {
    // A colour frame is shown by its luminance.
    const auto luminance = itk::RGBToLuminanceImageFilter<TImage, View>::New();
    luminance->SetInput(frame);
    luminance->Update();
    return luminance->GetOutput();
  }
  else if constexpr (TImage::ImageDimension == 2)
  {
    const auto cast = itk::CastImageFilter<TImage, View>::New();
    cast->SetInput(frame);
    cast->Update();
    return cast->GetOutput();
  }
  else
  {
    auto region = frame->GetLargestPossibleRegion();
    region.SetIndex(cutAxis, region.GetIndex(cutAxis) + static_cast<itk::IndexValueType>(region.GetSize(cutAxis) / 2));
    region.SetSize(cutAxis, 0);
    const auto extract = itk::ExtractImageFilter<TImage, View>::New();
    extract->SetInput(frame);
    extract->SetExtractionRegion(region);
    extract->SetDirectionCollapseToIdentity(); // only shown, and the direction may be oblique
    extract->Update();
    return extract->GetOutput();
  }
}

/** Runs `filter` (an image filter with SetT and GetRenderSeconds) at t = i / (frames - 1) for
 * i = 0..frames-1, writes each frame to FrameFileName(pattern, i) (pattern: the third positional
 * of `args`; as an image, or by `writeFrame` when it is given) and, with --montage FILE, all of
 * them side by side (MontageView), after checking that they fit in --max-memory. Returns the
 * seconds spent rendering. */
template <typename TFilter>
double
WriteFrames(TFilter * filter, const Arguments & args, unsigned int frames,
            const std::function<void(const typename TFilter::OutputImageType *, const std::string &)> & writeFrame = {})
{
  using Image = typename TFilter::OutputImageType;
  const std::string pattern = args.Positionals()[2];
  const std::string montageFile = args.Get("montage");
  if (!montageFile.empty())
  {
    filter->UpdateOutputInformation();
    const auto & size = filter->GetOutput()->GetLargestPossibleRegion().GetSize();
    // Each frame's view is held as float until the 8-bit montage is made.
    CheckMemory(args,
                5.0 * frames * static_cast<double>(size[0]) * static_cast<double>(size[1]),
                "the montage of " + std::to_string(frames) + " frames of " + std::to_string(size[0]) + " x " +
                  std::to_string(size[1]) + " pixels");
  }
  std::vector<itk::Image<float, 2>::ConstPointer> montage;
  double                                          renderSeconds = 0.0;
  for (unsigned int i = 0; i < frames; ++i)
  {
    filter->SetT(static_cast<double>(i) / (frames - 1));
    filter->Update();
    renderSeconds += filter->GetRenderSeconds();
    if (writeFrame)
    {
      writeFrame(filter->GetOutput(), FrameFileName(pattern, i));
    }
    else
    {
      const auto writer = itk::ImageFileWriter<Image>::New();
      writer->SetInput(filter->GetOutput());
      writer->SetFileName(FrameFileName(pattern, i));
      writer->Update();
    }
    if (!montageFile.empty())
    {
      montage.push_back(MontageView<Image>(filter->GetOutput()));
    }
  }
  if (!montageFile.empty())
  {
    WriteMontage(montage, montageFile);
  }
  return renderSeconds;
}

/** The seconds of one leave-out run: wall seconds of each rebuild, and the UoS filter's stages
 * summed over threads, for `Pairs` pairs of kept slices. */
struct LeaveOutSeconds
{
  itk::SizeValueType Pairs{ 0 };
  double             Uos{ 0.0 };
  double             Linear{ 0.0 };
  double             Demons{ 0.0 };
  double             Model{ 0.0 };
  double             Match{ 0.0 };
  double             Field{ 0.0 };
  double             Render{ 0.0 };
};

/** The options of uos slices that set up its filter (grey and label mode), shared by evaluate and
 * bench slices. */
const OptionTable &
SliceOptions();

/** The leave-out protocol of uos evaluate on `truth`: keeps every `factor`-th slice, rebuilds the
 * others with UoS (the options of the command line) and the baselines, and adds the scores and
 * seconds to `json` (with the peak memory after the UoS rebuild). */
LeaveOutSeconds
LeaveOut(const Arguments & args, const Volume * truth, itk::IndexValueType factor, Json & json);

// The subcommands.
int
Spheres(int argc, char ** argv);
int
Match(int argc, char ** argv);
int
Bench(int argc, char ** argv);
int
Morph(int argc, char ** argv);
int
Register(int argc, char ** argv);
int
Slices(int argc, char ** argv);
int
Evaluate(int argc, char ** argv);
int
Mirror(int argc, char ** argv);
int
Shapes(int argc, char ** argv);

} // namespace uos

#endif
