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
// Property-based stress: random small images (any size from 1 to 40, any pixel values including NaN
// and infinity, random spacing, origin and direction) through each filter. Each run must end in an
// itk::ExceptionObject with a message or in a valid output that keeps the documented invariants.

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "itkUnionOfSpheresMorphImageFilter.h"
#include "itkUnionOfSpheresShapeInterpolationImageFilter.h"
#include "itkUnionOfSpheresSliceInterpolationImageFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <cmath>
#include <limits>
#include <random>

namespace
{
/** Random images of one kind, reproducibly from a seed. */
class RandomImages
{
public:
  explicit RandomImages(unsigned int seed)
    : m_Random(seed)
  {}

  /** An image of `size` (any axis 1 to 40 when 0), random spacing, origin and a rotation, pixels
   * from one of: noise, a constant, blobs, and each with a few NaN or infinite pixels. */
  template <typename TImage>
  typename TImage::Pointer
  Make(typename TImage::SizeType size, bool allowNonFinite)
  {
    constexpr unsigned int Dimension = TImage::ImageDimension;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      size[d] = size[d] > 0 ? size[d] : 1 + m_Random() % 40;
    }
    auto image = TImage::New();
    image->SetRegions(size);
    image->Allocate();
    typename TImage::SpacingType spacing;
    typename TImage::PointType   origin;
    for (unsigned int d = 0; d < Dimension; ++d)
    {
      spacing[d] = std::uniform_real_distribution<double>(0.05, 5.0)(m_Random);
      origin[d] = std::uniform_real_distribution<double>(-100.0, 100.0)(m_Random);
    }
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    const double angle = std::uniform_real_distribution<double>(-3.2, 3.2)(m_Random);
    image->SetDirection(UnionOfSpheresTest::TurnedDirection<TImage>(angle));
    const unsigned int kind = m_Random() % 3;
    const double       level = std::uniform_real_distribution<double>(-1000.0, 1000.0)(m_Random);
    for (itk::ImageRegionIterator<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      double value = level;
      if (kind == 0)
      {
        value = std::uniform_real_distribution<double>(0.0, 255.0)(m_Random);
      }
      else if (kind == 2)
      {
        value = (it.GetIndex()[0] / 5 + it.GetIndex()[1] / 7) % 2 == 0 ? 200.0 : 10.0;
      }
      it.Set(static_cast<typename TImage::PixelType>(value));
    }
    if (allowNonFinite && m_Random() % 4 == 0)
    {
      typename TImage::IndexType index;
      for (unsigned int d = 0; d < Dimension; ++d)
      {
        index[d] = static_cast<itk::IndexValueType>(m_Random() % size[d]);
      }
      image->SetPixel(
        index, m_Random() % 2 ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity());
    }
    return image;
  }

  /** A binary copy: 1 where `image` is above its mean, 0 elsewhere. */
  template <typename TImage, typename TBinary>
  static typename TBinary::Pointer
  BinaryOf(const TImage * image)
  {
    double sum = 0.0;
    for (itk::ImageRegionConstIterator<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      sum += std::isfinite(it.Get()) ? it.Get() : 0.0;
    }
    const double mean = sum / static_cast<double>(image->GetLargestPossibleRegion().GetNumberOfPixels());
    auto         binary = TBinary::New();
    binary->CopyInformation(image);
    binary->SetRegions(image->GetLargestPossibleRegion());
    binary->Allocate();
    itk::ImageRegionConstIterator<TImage> in(image, image->GetLargestPossibleRegion());
    for (itk::ImageRegionIterator<TBinary> it(binary, binary->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it, ++in)
    {
      it.Set(in.Get() > mean ? 1 : 0);
    }
    return binary;
  }

private:
  std::mt19937 m_Random;
};

/** Runs `run`; an itk::ExceptionObject must say something, anything else fails the test. Returns
 * whether it ran through. */
template <typename TRun>
bool
RunsOrRefusesClearly(const TRun & run, unsigned int trial)
{
  try
  {
    run();
    return true;
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_GT(std::string(e.GetDescription()).size(), 10u) << "trial " << trial << ": " << e.what();
    return false;
  }
}

using Image2 = itk::Image<float, 2>;
using Volume = itk::Image<float, 3>;
using Binary2 = itk::Image<unsigned char, 2>;
constexpr unsigned int Trials = 30;
} // namespace

TEST(UnionOfSpheresStress, ImageBuilderOnRandomImages)
{
  RandomImages random(1);
  unsigned int built = 0;
  for (unsigned int trial = 0; trial < Trials; ++trial)
  {
    const auto image = random.Make<Image2>({ { 0, 0 } }, true);
    built += RunsOrRefusesClearly(
      [&] {
        auto builder = itk::ImageToUnionOfSpheresFilter<Image2, itk::UnionOfSpheres<double, 3>>::New();
        builder->SetInput(image);
        builder->Update();
        EXPECT_GT(builder->GetOutput()->GetNumberOfSpheres(), 0u) << "trial " << trial;
      },
      trial);
  }
  std::cout << built << " of " << Trials << " random images built" << std::endl;
  EXPECT_GT(built, Trials / 2);
}

TEST(UnionOfSpheresStress, MorphOnRandomPairsGivesBackImageAAtTimeZero)
{
  RandomImages random(2);
  unsigned int morphed = 0;
  for (unsigned int trial = 0; trial < Trials; ++trial)
  {
    const auto a = random.Make<Image2>({ { 0, 0 } }, true);
    const auto b = random.Make<Image2>(a->GetLargestPossibleRegion().GetSize(), true);
    b->CopyInformation(a);
    morphed += RunsOrRefusesClearly(
      [&] {
        auto morph = itk::UnionOfSpheresMorphImageFilter<Image2>::New();
        morph->SetInput1(a);
        morph->SetInput2(b);
        morph->SetT(0.0);
        morph->Update();
        UnionOfSpheresTest::ExpectSamePixels<Image2>(a, morph->GetOutput(), "trial " + std::to_string(trial));
      },
      trial);
  }
  std::cout << morphed << " of " << Trials << " random pairs morphed" << std::endl;
  EXPECT_GT(morphed, Trials / 3);
}

TEST(UnionOfSpheresStress, BinaryBuilderAndShapesOnRandomMasks)
{
  RandomImages random(3);
  unsigned int interpolated = 0;
  for (unsigned int trial = 0; trial < Trials; ++trial)
  {
    const auto a = RandomImages::BinaryOf<Image2, Binary2>(random.Make<Image2>({ { 0, 0 } }, false));
    const auto b = RandomImages::BinaryOf<Image2, Binary2>(random.Make<Image2>({ { 0, 0 } }, false));
    RunsOrRefusesClearly(
      [&] {
        auto builder = itk::BinaryImageToUnionOfSpheresFilter<Binary2, itk::UnionOfSpheres<double, 2>>::New();
        builder->SetInput(a);
        builder->Update();
      },
      trial);
    interpolated += RunsOrRefusesClearly(
      [&] {
        auto shapes = itk::UnionOfSpheresShapeInterpolationImageFilter<Binary2>::New();
        shapes->SetInput1(a);
        shapes->SetInput2(b);
        shapes->SetT(0.0);
        shapes->Update();
        UnionOfSpheresTest::ExpectSamePixels<Binary2>(a, shapes->GetOutput(), "trial " + std::to_string(trial));
      },
      trial);
  }
  // A third of the masks are empty (from constant images), which is refused.
  std::cout << interpolated << " of " << Trials << " random mask pairs interpolated" << std::endl;
  EXPECT_GT(interpolated, Trials / 5);
}

TEST(UnionOfSpheresStress, SlicesOfRandomVolumesKeepTheirInputSlices)
{
  RandomImages random(4);
  unsigned int interpolated = 0;
  for (unsigned int trial = 0; trial < Trials; ++trial)
  {
    const auto volume =
      random.Make<Volume>({ { 1 + trial % 24, 1 + (trial * 7) % 24, 1 + trial % 5 } }, trial % 3 == 0);
    interpolated += RunsOrRefusesClearly(
      [&] {
        auto slices = itk::UnionOfSpheresSliceInterpolationImageFilter<Volume>::New();
        slices->SetInput(volume);
        slices->SetNumberOfIntermediateSlices(1 + trial % 2);
        slices->Update();
        const auto factor = static_cast<itk::IndexValueType>(slices->GetSliceFactor());
        for (itk::ImageRegionConstIterator<Volume> it(volume, volume->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
        {
          auto index = it.GetIndex();
          index[2] *= factor;
          ASSERT_EQ(slices->GetOutput()->GetPixel(index), it.Get()) << "trial " << trial;
        }
      },
      trial);
  }
  std::cout << interpolated << " of " << Trials << " random volumes interpolated" << std::endl;
  EXPECT_GT(interpolated, Trials / 3);
}
