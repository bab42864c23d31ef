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
#include "uosCommon.h"
#include "itksys/SystemInformation.hxx"
#include "itksys/SystemTools.hxx"
#include <nlohmann/json.hpp>
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#ifdef __GLIBC__
#  include <malloc.h>
#endif
#ifdef _WIN32
#  include <io.h>
#else
#  include <unistd.h>
#endif

namespace uos
{

namespace
{

/** Whether standard error is a terminal (where a progress line can be redrawn). */
bool
StandardErrorIsATerminal()
{
#ifdef _WIN32
  return _isatty(_fileno(stderr)) != 0;
#else
  return isatty(STDERR_FILENO) != 0;
#endif
}

/** The options every command takes. */
const OptionTable commonOptions{ { "help", true }, { "json", true }, { "max-memory" } };

/** Whether `name` is an option of `table` (with `flag`, a flag of it). */
bool
InTable(const OptionTable & table, const std::string & name, bool flag)
{
  return std::any_of(
    table.begin(), table.end(), [&](const Option & option) { return option.Name == name && (!flag || option.IsFlag); });
}
} // namespace

OptionTable
Join(OptionTable table, const OptionTable & more)
{
  table.insert(table.end(), more.begin(), more.end());
  return table;
}

Arguments::Arguments(int argc, char ** argv, int first, OptionTable table)
  : m_Table(std::move(table))
{
  for (int i = first; i < argc; ++i)
  {
    const std::string word = argv[i];
    if (word.size() > 2 && word.compare(0, 2, "--") == 0)
    {
      // --name value, or --name=value.
      const std::size_t equals = word.find('=');
      const std::string name = word.substr(2, equals == std::string::npos ? std::string::npos : equals - 2);
      const bool        isFlag = InTable(commonOptions, name, true) || InTable(m_Table, name, true);
      if (m_Options.count(name) != 0)
      {
        throw std::invalid_argument("option --" + name + " is given twice; give it once");
      }
      if (isFlag)
      {
        if (equals != std::string::npos)
        {
          throw std::invalid_argument("option --" + name + " is a flag and takes no value");
        }
        m_Options[name] = "";
        continue;
      }
      if (equals == std::string::npos && i + 1 >= argc)
      {
        throw std::invalid_argument("option --" + name + " needs a value");
      }
      const std::string value = equals == std::string::npos ? std::string(argv[++i]) : word.substr(equals + 1);
      if (value.empty())
      {
        throw std::invalid_argument("option --" + name + " needs a value, not an empty one");
      }
      m_Options[name] = value;
    }
    else
    {
      m_Positionals.push_back(word);
    }
  }
}

std::string
Arguments::Get(const std::string & name, const std::string & fallback) const
{
  const auto it = m_Options.find(name);
  return it == m_Options.end() ? fallback : it->second;
}

double
Arguments::GetNumber(const std::string & name, double fallback) const
{
  const auto it = m_Options.find(name);
  if (it == m_Options.end())
  {
    return fallback;
  }
  std::size_t used = 0;
  double      value = 0.0;
  try
  {
    value = std::stod(it->second, &used);
  }
  catch (const std::exception &)
  {
    used = 0;
  }
  if (used != it->second.size() || !std::isfinite(value))
  {
    throw std::invalid_argument("--" + name + " takes a number, not '" + it->second + "'");
  }
  return value;
}

double
Arguments::GetNumberAtLeast(const std::string & name, double fallback, double low) const
{
  if (!this->Has(name))
  {
    return fallback;
  }
  const double value = this->GetNumber(name, fallback);
  if (value < low)
  {
    std::ostringstream message;
    message << std::setprecision(15) << "--" << name << " takes a number of at least " << low << ", not "
            << this->Get(name);
    throw std::invalid_argument(message.str());
  }
  return value;
}

double
Arguments::GetNumberInRange(const std::string & name, double fallback, double low, double high, bool lowExcluded) const
{
  if (!this->Has(name))
  {
    return fallback;
  }
  const double value = this->GetNumber(name, fallback);
  if (value < low || value > high || (lowExcluded && value == low))
  {
    std::ostringstream message;
    message << std::setprecision(15) << "--" << name << " takes a number in " << (lowExcluded ? "(" : "[") << low
            << ", " << high << "], not " << this->Get(name);
    throw std::invalid_argument(message.str());
  }
  return value;
}

double
Arguments::GetWholeNumber(const std::string & name, double fallback, double low, double high) const
{
  const double value = this->GetNumber(name, fallback);
  if (value != std::floor(value) || value < low || value > high)
  {
    // A fallback outside the range marks an option without default: a required one.
    std::ostringstream message;
    message << std::setprecision(15) << "--" << name << (this->Has(name) ? " takes" : " is required: give it")
            << " a whole number";
    // The widest range, that of the whole numbers a double holds, goes without saying.
    if (low > -std::ldexp(1.0, 53) || high < std::ldexp(1.0, 53))
    {
      message << " from " << low << " to " << high;
    }
    if (this->Has(name))
    {
      message << ", not " << this->Get(name);
    }
    throw std::invalid_argument(message.str());
  }
  return value;
}

void
Arguments::Expect(std::size_t n, const OptionTable & known) const
{
  if (m_Positionals.size() != n)
  {
    throw std::invalid_argument("expected " + std::to_string(n) + " arguments, got " +
                                std::to_string(m_Positionals.size()) + " (see --help)");
  }
  for (const auto & given : m_Options)
  {
    if (!InTable(commonOptions, given.first, false) && !InTable(known, given.first, false))
    {
      throw std::invalid_argument("unknown option --" + given.first + " (see --help)");
    }
  }
  this->GetNumberAtLeast("max-memory", 0.0, 0.001);
}

void
CheckMemory(const Arguments & args, double bytes, const std::string & what)
{
  itksys::SystemInformation machine;
  machine.RunMemoryCheck();
  const double machineGB = static_cast<double>(machine.GetTotalPhysicalMemory()) * 1048576.0 / 1e9;
  const double limitGB = args.GetNumberAtLeast("max-memory", 0.75 * machineGB, 0.001);
  if (bytes > limitGB * 1e9)
  {
    std::ostringstream message;
    message << std::setprecision(3) << what << " needs about " << bytes / 1e9 << " GB, more than --max-memory "
            << limitGB << " GB" << (args.Has("max-memory") ? "" : " (three quarters of this machine's memory)")
            << "; ask for less, or raise --max-memory";
    throw std::invalid_argument(message.str());
  }
}

void
CheckImageFits(const Arguments & args, const std::string & fileName, double bytesPerPixel)
{
  if (itksys::SystemTools::FileIsDirectory(fileName))
  {
    return;
  }
  const auto  io = CheckImageFile(fileName);
  double      pixels = 1.0;
  std::string size;
  for (unsigned int d = 0; d < io->GetNumberOfDimensions(); ++d)
  {
    pixels *= static_cast<double>(io->GetDimensions(d));
    size += (d > 0 ? " x " : "") + std::to_string(io->GetDimensions(d));
  }
  CheckMemory(args,
              pixels * bytesPerPixel + static_cast<double>(io->GetImageSizeInBytes()),
              "reading " + fileName + " (" + size + " pixels)");
}

void
Json::Add(const std::string & key, double value)
{
  std::ostringstream s;
  if (std::isfinite(value))
  {
    s << std::setprecision(10) << value;
  }
  else
  {
    s << "null";
  }
  m_Fields.push_back({ key, s.str(), s.str() });
}

namespace
{
/** A string as a JSON string: nlohmann-json escapes quotes, backslashes and control characters
 * (a newline in a file name), and replaces bytes that are not UTF-8. */
std::string
Quoted(const std::string & text)
{
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}
} // namespace

void
Json::Add(const std::string & key, const std::string & value)
{
  m_Fields.push_back({ key, Quoted(value), value });
}

void
Json::AddRaw(const std::string & key, const std::string & json)
{
  // Parsed to be sure it is JSON; written as given.
  if (!nlohmann::json::accept(json))
  {
    throw std::logic_error("Json::AddRaw: not JSON: " + json);
  }
  m_Fields.push_back({ key, json, json });
}

std::string
Json::Get(const std::string & key) const
{
  for (const auto & field : m_Fields)
  {
    if (field.Key == key)
    {
      return field.Json;
    }
  }
  throw std::out_of_range("Json::Get: no field " + key);
}

std::string
Json::Str() const
{
  std::string s = "{";
  for (std::size_t i = 0; i < m_Fields.size(); ++i)
  {
    s += (i ? ", " : "") + Quoted(m_Fields[i].Key) + ": " + m_Fields[i].Json;
  }
  return s + "}";
}

void
Json::Print(std::ostream & os, bool asJson) const
{
  if (asJson)
  {
    os << Str() << std::endl;
    return;
  }
  for (const auto & field : m_Fields)
  {
    os << field.Key << ": " << field.Text << "\n";
  }
  os << std::flush;
}

void
WatchProgress(itk::ProcessObject * filter, const std::string & label,
              const std::function<std::string(double)> & describeDone)
{
  if (!StandardErrorIsATerminal())
  {
    return;
  }
  // ProcessObject::UpdateProgress() invokes the event on the non-const filter: a plain observer.
  const Stopwatch watch;
  filter->AddObserver(itk::ProgressEvent(), [filter, label, watch, describeDone](const itk::EventObject &) {
    const double       progress = std::min(1.0, std::max(0.0, static_cast<double>(filter->GetProgress())));
    const double       elapsed = watch.Seconds();
    const int          width = 30;
    const auto         done = static_cast<int>(progress * width + 0.5);
    std::ostringstream line;
    line << "\r" << label << " [" << std::string(done, '#') << std::string(width - done, ' ') << "] " << std::setw(3)
         << static_cast<int>(progress * 100.0) << "%  " << (describeDone ? describeDone(progress) + ", " : "")
         << std::fixed << std::setprecision(1) << elapsed << " s elapsed";
    if (progress > 0.0 && progress < 1.0)
    {
      line << ", about " << elapsed * (1.0 - progress) / progress << " s left";
    }
    // Blanks over what a longer line before left.
    line << "          " << (progress >= 1.0 ? "\n" : "");
    std::cerr << line.str() << std::flush;
  });
}

double
PeakMemoryMB()
{
  std::ifstream status("/proc/self/status");
  std::string   line;
  while (std::getline(status, line))
  {
    if (line.compare(0, 6, "VmHWM:") == 0)
    {
      return std::stod(line.substr(6)) / 1024.0;
    }
  }
  return 0.0;
}

void
ResetPeakMemory()
{
#ifdef __GLIBC__
  // Heap freed by earlier work would otherwise count as this work's.
  malloc_trim(0);
#endif
  // Writing 5 to clear_refs resets the peak resident set size (Linux 4.0 and later).
  std::ofstream("/proc/self/clear_refs") << "5";
}

VolumeIO::VolumeFile
ReadCheckedVolume(const std::string & path)
{
  if (!itksys::SystemTools::FileIsDirectory(path))
  {
    CheckImageFile(path);
  }
  return VolumeIO::ReadVolume(path);
}

unsigned int
ImageDimensionOf(const std::string & fileName)
{
  const auto   io = CheckImageFile(fileName);
  unsigned int dimension = io->GetNumberOfDimensions();
  // A 3D file of one slice is a 2D image.
  while (dimension > 2 && io->GetDimensions(dimension - 1) == 1)
  {
    --dimension;
  }
  return dimension;
}

double
SphericityOption(const Arguments & args, double fallback)
{
  return args.GetNumberInRange("sphericity", fallback, 0.0, 1.0, true);
}

itk::MatchingOptions
ParseMatchingOptions(const Arguments & args, itk::MatchingOptions defaults)
{
  itk::MatchingOptions options = defaults;
  if (args.Has("weights"))
  {
    const std::string   text = args.Get("weights");
    std::istringstream  words(text);
    std::vector<double> w;
    std::string         word;
    const std::string   refusal =
      "--weights takes four numbers wp,ws,wf,wz, each finite and at least 0, not '" + text + "'";
    while (std::getline(words, word, ','))
    {
      std::size_t used = 0;
      try
      {
        w.push_back(std::stod(word, &used));
      }
      catch (const std::exception &)
      {
        used = 0;
      }
      // stod takes "nan" and "inf", which the matching would refuse only after the unions are built.
      if (used == 0 || used != word.size() || !std::isfinite(w.back()) || w.back() < 0.0)
      {
        throw std::invalid_argument(refusal);
      }
    }
    if (w.size() != 4)
    {
      throw std::invalid_argument(refusal);
    }
    options.PositionWeight = w[0];
    options.RadiusWeight = w[1];
    options.FeatureWeight = w[2];
    options.HeightWeight = w[3];
  }
  options.CandidatesPerSphere = static_cast<itk::SizeValueType>(
    args.GetWholeNumber("candidates", static_cast<double>(defaults.CandidatesPerSphere), 0, 1e6));
  return options;
}

namespace
{
/** A path as the file system resolves it: links followed where it exists, else made absolute. */
std::string
ResolvedPath(const std::string & path)
{
  std::string full = itksys::SystemTools::CollapseFullPath(path);
  while (full.size() > 1 && full.back() == '/')
  {
    full.pop_back();
  }
  return itksys::SystemTools::FileExists(full) ? itksys::SystemTools::GetRealPath(full) : full;
}

/** Why no file can be made in `directory`, or "" if one can: a file is made and removed, since
 * permissions alone do not tell (root may write anywhere by them, but not in /proc). */
std::string
WhyNoFileCanBeMadeIn(const std::string & directory)
{
  std::string probe = directory + "/.uos-write-check-XXXXXX";
  const int   descriptor = mkstemp(probe.data());
  if (descriptor < 0)
  {
    return std::strerror(errno);
  }
  close(descriptor);
  unlink(probe.c_str());
  return {};
}
} // namespace

void
CheckOutputs(const std::vector<std::string> & inputs, const std::vector<std::string> & outputs)
{
  std::map<std::string, std::string> seen;
  std::map<std::string, std::string> whyNotByDirectory;
  for (const auto & input : inputs)
  {
    seen.emplace(ResolvedPath(input), "the input " + input);
  }
  for (const auto & output : outputs)
  {
    if (output.empty())
    {
      continue;
    }
    const std::string resolved = ResolvedPath(output);
    const auto [it, added] = seen.emplace(resolved, "the output " + output);
    if (!added)
    {
      throw std::invalid_argument("the output " + output + " is " + it->second +
                                  "; give each output a path of its own");
    }
    // Checked before the work, so that a bad path does not fail after other outputs are written.
    const std::string directory = itksys::SystemTools::GetFilenamePath(resolved);
    if (!itksys::SystemTools::FileIsDirectory(directory))
    {
      throw std::invalid_argument("cannot write the output " + output + ": the directory " + directory +
                                  " does not exist");
    }
    if (itksys::SystemTools::FileExists(resolved) &&
        !itksys::SystemTools::TestFileAccess(resolved, itksys::TEST_FILE_WRITE))
    {
      throw std::invalid_argument("cannot write the output " + output + ": permission denied");
    }
    // One trial per directory: a morph may write 10000 frames into one.
    const auto [tried, first] = whyNotByDirectory.emplace(directory, std::string());
    if (first)
    {
      tried->second = WhyNoFileCanBeMadeIn(directory);
    }
    const std::string & why = tried->second;
    if (!why.empty())
    {
      throw std::invalid_argument("cannot write the output " + output + ": no file can be made in " + directory + " (" +
                                  why + ")");
    }
  }
}

void
CheckFileOutput(const std::string & path)
{
  if (!path.empty() && itksys::SystemTools::FileIsDirectory(path))
  {
    throw std::invalid_argument("the output " + path + " is a directory; give a file name");
  }
}

void
CheckImageWriter(const std::string & path)
{
  CheckFileOutput(path);
  if (!path.empty() && !itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::WriteMode))
  {
    throw std::invalid_argument("cannot write the output " + path + ": no ITK image writer takes the extension '" +
                                itksys::SystemTools::GetFilenameLastExtension(path) +
                                "' (ITK's writers take .mha, .nii.gz, .nrrd, .tif and .png, for example)");
  }
}

void
CheckFrameOutputs(const Arguments & args, bool framesAreImages)
{
  const auto & positionals = args.Positionals();
  const auto   frames = static_cast<unsigned int>(args.GetWholeNumber("frames", 0, 2, MaximumFrames));
  const auto   paths = FramePaths(positionals[2], frames, args.Get("montage"));
  CheckOutputs({ positionals[0], positionals[1] }, paths);
  for (std::size_t k = 0; k < paths.size(); ++k)
  {
    const bool isMontage = k + 1 == paths.size();
    if (framesAreImages || isMontage)
    {
      CheckImageWriter(paths[k]);
    }
    else
    {
      CheckFileOutput(paths[k]);
    }
  }
}

std::vector<std::string>
FramePaths(const std::string & pattern, unsigned int frames, const std::string & montage)
{
  std::vector<std::string> paths;
  for (unsigned int i = 0; i < frames; ++i)
  {
    paths.push_back(FrameFileName(pattern, i));
  }
  paths.push_back(montage);
  return paths;
}

std::string
FrameFileName(const std::string & pattern, unsigned int i)
{
  static const std::regex oneInteger("^([^%]|%%)*%[0-9]*d([^%]|%%)*$");
  if (!std::regex_match(pattern, oneInteger))
  {
    throw std::invalid_argument("OUT_PATTERN must hold one integer conversion such as %03d: '" + pattern + "'");
  }
  std::vector<char> name(pattern.size() + 32);
  std::snprintf(name.data(), name.size(), pattern.c_str(), i);
  return name.data();
}

void
WriteMontage(const std::vector<itk::Image<float, 2>::ConstPointer> & frames, const std::string & fileName)
{
  using Frame = itk::Image<float, 2>;
  using Montage = itk::Image<unsigned char, 2>;
  if (frames.empty())
  {
    throw std::invalid_argument("no frames for the montage");
  }
  // Frames side by side, top-aligned; a shorter one leaves black below it.
  std::vector<itk::IndexValueType> left{ 0 };
  itk::SizeValueType               height = 0;
  for (const auto & frame : frames)
  {
    left.push_back(left.back() + static_cast<itk::IndexValueType>(frame->GetLargestPossibleRegion().GetSize(0)));
    height = std::max(height, frame->GetLargestPossibleRegion().GetSize(1));
  }
  float lo = itk::NumericTraits<float>::max();
  float hi = itk::NumericTraits<float>::NonpositiveMin();
  for (const auto & frame : frames)
  {
    for (itk::ImageRegionConstIterator<Frame> it(frame, frame->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      lo = std::min(lo, it.Get());
      hi = std::max(hi, it.Get());
    }
  }
  const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
  auto         montage = Montage::New();
  montage->SetRegions(Montage::SizeType{ { static_cast<itk::SizeValueType>(left.back()), height } });
  montage->Allocate(true);
  for (std::size_t f = 0; f < frames.size(); ++f)
  {
    for (itk::ImageRegionConstIterator<Frame> it(frames[f], frames[f]->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      const auto         index = it.GetIndex() - frames[f]->GetLargestPossibleRegion().GetIndex();
      Montage::IndexType at{ { left[f] + index[0], index[1] } };
      montage->SetPixel(at, static_cast<unsigned char>(std::lround((it.Get() - lo) * scale)));
    }
  }
  auto writer = itk::ImageFileWriter<Montage>::New();
  writer->SetInput(montage);
  writer->SetFileName(fileName);
  writer->Update();
}

} // namespace uos
