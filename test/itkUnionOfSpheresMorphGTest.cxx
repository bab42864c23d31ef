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
#include "itkEuler2DTransform.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkResampleImageFilter.h"
#include "itkRGBPixel.h"
#include "itkUnionOfSpheresMatcher.h"
#include "itkUnionOfSpheresColorMorphImageFilter.h"
#include "itkUnionOfSpheresInterpolator.h"
#include "itkUnionOfSpheresMorphImageFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <functional>
#include <cmath>
#include <limits>
#include <sstream>

namespace
{
using Image = itk::Image<float, 2>;
using Morph = itk::UnionOfSpheresMorphImageFilter<Image>;

using UnionOfSpheresTest::Pi;

/** Bright discs (value `brightness`, radius, centre x, y) on a dark background of 128 x `height`. */
Image::Pointer
MakeDiscs(const std::vector<std::array<double, 3>> & discs, float brightness = 200.0f, itk::SizeValueType height = 64)
{
  auto image = Image::New();
  image->SetRegions(Image::SizeType{ { 128, height } });
  image->Allocate();
  for (itk::ImageRegionIterator<Image> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    float value = 0.0f;
    for (const auto & disc : discs)
    {
      if (std::hypot(it.GetIndex()[0] - disc[1], it.GetIndex()[1] - disc[2]) <= disc[0])
      {
        value = brightness;
      }
    }
    it.Set(value);
  }
  return image;
}

/** Blobs above `threshold`: their number, total area (pixels) and centroid. */
struct Blobs
{
  unsigned long Count{ 0 };
  double        Area{ 0 };
  double        X{ 0 };
  double        Y{ 0 };
};

Blobs
FindBlobs(const Image * image, float threshold)
{
  // 8-connected components of the pixels above the threshold, by flood fill. (ITK's
  // ConnectedComponentImageFilter trips UBSan's pointer-overflow check inside ITK 5.2.)
  const auto        region = image->GetLargestPossibleRegion();
  const auto        width = static_cast<long>(region.GetSize(0));
  const auto        height = static_cast<long>(region.GetSize(1));
  std::vector<char> above(width * height, 0);
  std::vector<char> seen(width * height, 0);
  Blobs             blobs;
  for (itk::ImageRegionConstIterator<Image> it(image, region); !it.IsAtEnd(); ++it)
  {
    const long x = it.GetIndex()[0] - region.GetIndex(0);
    const long y = it.GetIndex()[1] - region.GetIndex(1);
    if (it.Get() > threshold)
    {
      above[y * width + x] = 1;
      blobs.Area += 1;
      blobs.X += it.GetIndex()[0];
      blobs.Y += it.GetIndex()[1];
    }
  }
  std::vector<long> stack;
  for (long start = 0; start < width * height; ++start)
  {
    if (!above[start] || seen[start])
    {
      continue;
    }
    ++blobs.Count;
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty())
    {
      const long p = stack.back();
      stack.pop_back();
      for (long dy = -1; dy <= 1; ++dy)
      {
        for (long dx = -1; dx <= 1; ++dx)
        {
          const long x = p % width + dx;
          const long y = p / width + dy;
          if (x >= 0 && y >= 0 && x < width && y < height && above[y * width + x] && !seen[y * width + x])
          {
            seen[y * width + x] = 1;
            stack.push_back(y * width + x);
          }
        }
      }
    }
  }
  if (blobs.Area > 0)
  {
    blobs.X /= blobs.Area;
    blobs.Y /= blobs.Area;
  }
  return blobs;
}

Image::Pointer
Blend(const Image * a, const Image * b, double t)
{
  auto out = Image::New();
  out->CopyInformation(a);
  out->SetRegions(a->GetLargestPossibleRegion());
  out->Allocate();
  itk::ImageRegionConstIterator<Image> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<Image> ib(b, b->GetLargestPossibleRegion());
  for (itk::ImageRegionIterator<Image> it(out, out->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it, ++ia, ++ib)
  {
    it.Set(static_cast<float>((1 - t) * ia.Get() + t * ib.Get()));
  }
  return out;
}

double
MaximumDifference(const Image * a, const Image * b)
{
  double                               worst = 0.0;
  itk::ImageRegionConstIterator<Image> ia(a, a->GetLargestPossibleRegion());
  for (itk::ImageRegionConstIterator<Image> ib(b, b->GetLargestPossibleRegion()); !ib.IsAtEnd(); ++ia, ++ib)
  {
    worst = std::max(worst, static_cast<double>(std::abs(ia.Get() - ib.Get())));
  }
  return worst;
}

constexpr auto ReadInput = &UnionOfSpheresTest::ReadInput<Image>;

/** A pixel-tracking morph with the settings the filter documents for motions larger than the
 * objects. */
Morph::Pointer
LargeMotionMorph(const Image * a, const Image * b)
{
  auto morph = Morph::New();
  morph->SetInput1(a);
  morph->SetInput2(b);
  morph->SetRenderMode(itk::UnionOfSpheresRenderMode::PixelTracking);
  itk::MatchingOptions matching = morph->GetMatchingOptions();
  matching.RadiusWeight = 16;
  matching.HeightWeight = 16;
  matching.FeatureWeight = 0;
  matching.CandidatesPerSphere = 0;
  morph->SetMatchingOptions(matching);
  morph->ConsistencyFallbackOff();
  morph->SetOcclusionMargin(1.0);
  return morph;
}

Image::Pointer
MorphAt(Morph * morph, double t)
{
  morph->SetT(t);
  morph->Update();
  Image::Pointer frame = morph->GetOutput();
  frame->DisconnectPipeline();
  return frame;
}
/** A matching that pairs sphere i of A with sphere i of B, for n spheres. */
itk::SphereMatching
PairInOrder(unsigned int n)
{
  itk::SphereMatching matching;
  matching.Pairs.resize(n);
  for (unsigned int i = 0; i < n; ++i)
  {
    matching.Pairs[i].A = i;
    matching.Pairs[i].B = i;
  }
  return matching;
}

} // namespace

TEST(UnionOfSpheresInterpolation, CentresRadiiAndRotationsAtT)
{
  itk::SphereArrays a;
  a.Dimension = 2;
  a.Centers = { 0, 0, 10, 0 };
  a.Radii = { 2, 3 };
  itk::SphereArrays b;
  b.Dimension = 2;
  b.Centers = { 4, 2 };
  b.Radii = { 4 };
  itk::SphereMatching matching;
  matching.Pairs.resize(2);
  matching.Pairs[0].A = 0;
  matching.Pairs[0].B = 0;
  matching.Pairs[0].Rotation = { { 0, -1, 1, 0 } }; // 90 degrees
  matching.Pairs[1].A = 1;
  matching.Pairs[1].Extra = true; // fades

  itk::InterpolationOptions options;
  const auto                half = itk::InterpolateSpheres(a, b, matching, 0.5, options);
  ASSERT_EQ(half.Spheres.GetNumberOfSpheres(), 2u);
  EXPECT_DOUBLE_EQ(half.Spheres.Centers[0], 2.0);
  EXPECT_DOUBLE_EQ(half.Spheres.Centers[1], 1.0);
  EXPECT_DOUBLE_EQ(half.Spheres.Radii[0], 3.0);
  EXPECT_DOUBLE_EQ(half.Spheres.Radii[1], 1.5);
  EXPECT_DOUBLE_EQ(half.Spheres.Centers[2], 10.0); // a fading sphere stays in place
  EXPECT_NEAR(half.Rotations[0], std::cos(Pi / 4), 1e-12);
  EXPECT_NEAR(half.Rotations[2], std::sin(Pi / 4), 1e-12);

  options.RadiusInterpolation = itk::UnionOfSpheresRadiusInterpolation::Volume;
  options.UseFeatureRotations = false;
  const auto byArea = itk::InterpolateSpheres(a, b, matching, 0.5, options);
  EXPECT_DOUBLE_EQ(byArea.Spheres.Radii[0], std::sqrt((4.0 + 16.0) / 2));
  EXPECT_DOUBLE_EQ(byArea.Rotations[0], 1.0);
  EXPECT_DOUBLE_EQ(byArea.Rotations[2], 0.0);

  const auto end = itk::InterpolateSpheres(a, b, matching, 1.0, options);
  EXPECT_EQ(end.Spheres.GetNumberOfSpheres(), 1u); // the faded sphere is gone
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::InterpolateSpheres(a, b, matching, 1.5, options)); },
    "InterpolateSpheres: t must lie in [0, 1]");
  matching.Pairs[0].B = 7;
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::InterpolateSpheres(a, b, matching, 0.5, options)); },
    "InterpolateSpheres: the matching does not belong to these models");
}

TEST(UnionOfSpheresInterpolation, SlerpsThreeDimensionalRotations)
{
  itk::SphereArrays a;
  a.Centers = { 0, 0, 0 };
  a.Radii = { 1 };
  itk::SphereMatching matching;
  matching.Pairs.resize(1);
  matching.Pairs[0].A = 0;
  matching.Pairs[0].B = 0;
  matching.Pairs[0].Rotation = { { 1, 0, 0, 0, 0, -1, 0, 1, 0 } }; // 90 degrees about x
  const auto at = itk::InterpolateSpheres(a, a, matching, 1.0 / 3, itk::InterpolationOptions{});
  EXPECT_NEAR(at.Rotations[4], std::cos(Pi / 6), 1e-12);
  EXPECT_NEAR(at.Rotations[7], std::sin(Pi / 6), 1e-12);
  EXPECT_NEAR(at.Rotations[0], 1.0, 1e-12);
}

TEST(UnionOfSpheresInterpolation, TracksSurfacePointsToBothPartners)
{
  itk::SphereArrays a;
  a.Centers = { 0, 0, 0, 30, 0, 0 };
  a.Radii = { 5, 5 };
  itk::SphereArrays b;
  b.Centers = { 10, 0, 0, 30, 0, -2 };
  b.Radii = { 5, 5 };
  const itk::SphereMatching matching = PairInOrder(2);
  const auto                at = itk::InterpolateSpheres(a, b, matching, 0.5, itk::InterpolationOptions{});
  const itk::SurfaceTracker tracker(a, b, matching, at);
  const double              p[2] = { 6, 1 };
  double                    inA[2];
  double                    inB[2];
  ASSERT_TRUE(tracker.Track(p, inA, inB));
  EXPECT_NEAR(inA[0], 1.0, 1e-12); // the sphere at t is centred at x = 5
  EXPECT_NEAR(inA[1], 1.0, 1e-12);
  EXPECT_NEAR(inB[0], 11.0, 1e-12);
  EXPECT_NEAR(inB[1], 1.0, 1e-12);
  const double outside[2] = { 15.5, 0 };
  EXPECT_FALSE(tracker.Track(outside, inA, inB));
}

TEST(UnionOfSpheresInterpolation, HiddenSurfacePointsAreMarked)
{
  // A small sphere lies inside a big one in A; in B the big one has moved 20 away. Halfway, the
  // point above the small sphere is hidden in A (under the big sphere) but seen in B.
  itk::SphereArrays a;
  a.Centers = { 0, 0, 0, 0, 0, 0 };
  a.Radii = { 1, 5 };
  itk::SphereArrays b;
  b.Centers = { 0, 0, 0, 20, 0, 0 };
  b.Radii = { 1, 5 };
  const itk::SphereMatching matching = PairInOrder(2);
  const auto                at = itk::InterpolateSpheres(a, b, matching, 0.5, itk::InterpolationOptions{});
  const double              p[2] = { 0, 0 };
  double                    inA[2];
  double                    inB[2];
  const itk::SurfaceTracker withMargin(a, b, matching, at, 1.0);
  ASSERT_TRUE(withMargin.Track(p, inA, inB));
  EXPECT_TRUE(std::isnan(inA[0]) && std::isnan(inA[1]));
  EXPECT_DOUBLE_EQ(inB[0], 0.0);
  EXPECT_DOUBLE_EQ(inB[1], 0.0);
  // 4 radii deep: a margin of 4 or more accepts it, as does the default (no occlusion test).
  const itk::SurfaceTracker deepMargin(a, b, matching, at, 4.5);
  ASSERT_TRUE(deepMargin.Track(p, inA, inB));
  EXPECT_DOUBLE_EQ(inA[0], 0.0);
  const itk::SurfaceTracker noTest(a, b, matching, at);
  ASSERT_TRUE(noTest.Track(p, inA, inB));
  EXPECT_DOUBLE_EQ(inA[0], 0.0);
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::SurfaceTracker(a, b, matching, at, -1.0)); },
    "SurfaceTracker: the occlusion margin must be >= 0");
}

TEST(UnionOfSpheresMorph, EndsGiveBackTheInputsOnRealImages)
{
  auto morph = Morph::New();
  morph->SetInput1(ReadInput("RatLungSlice1.mha"));
  morph->SetInput2(ReadInput("RatLungSlice2.mha"));
  const auto first = MorphAt(morph, 0.0);
  const auto last = MorphAt(morph, 1.0);
  EXPECT_LE(MaximumDifference(first, ReadInput("RatLungSlice1.mha")), 0.5);
  EXPECT_LE(MaximumDifference(last, ReadInput("RatLungSlice2.mha")), 0.5);
  const auto middle = MorphAt(morph, 0.5);
  EXPECT_GT(MaximumDifference(middle, first), 10.0);
  EXPECT_EQ(morph->GetNumberOfModelBuilds(), 1u); // three frames, one build
  EXPECT_EQ(morph->GetNumberOfMatchings(), 1u);

  // Every model option builds the unions again; every matching option, RenderMode and FieldOptions
  // match them again without building them.
  const itk::HeightFieldModelOptions                                     model = morph->GetModelOptions();
  const std::vector<std::function<void(itk::HeightFieldModelOptions &)>> modelChanges{
    [](auto & o) { o.HeightScale = 12; },      [](auto & o) { o.AutomaticHeightScaleInSpacings = 12; },
    [](auto & o) { o.HeightOffset = 2; },      [](auto & o) { o.InvertIntensity = true; },
    [](auto & o) { o.Sphericity = 0.5; },      [](auto & o) { o.TargetNumberOfSpheres = 900; },
    [](auto & o) { o.BottomSampleStride = 3; }
  };
  morph->SetRenderMode(itk::UnionOfSpheresRenderMode::PixelTracking); // quicker to match
  MorphAt(morph, 0.5);
  itk::SizeValueType builds = morph->GetNumberOfModelBuilds();
  for (const auto & change : modelChanges)
  {
    itk::HeightFieldModelOptions changed = model;
    change(changed);
    morph->SetModelOptions(changed);
    MorphAt(morph, 0.5);
    EXPECT_EQ(morph->GetNumberOfModelBuilds(), ++builds);
  }
  morph->SetModelOptions(model);
  MorphAt(morph, 0.5);
  ++builds;
  const itk::MatchingOptions                                     matching = morph->GetMatchingOptions();
  const std::vector<std::function<void(itk::MatchingOptions &)>> matchingChanges{
    [](auto & o) { o.PositionWeight = 2; },       [](auto & o) { o.RadiusWeight = 2; },
    [](auto & o) { o.FeatureWeight = 0; },        [](auto & o) { o.HeightWeight = 2; },
    [](auto & o) { o.NormalizeLengths = false; }, [](auto & o) { o.CandidatesPerSphere = 8; },
    [](auto & o) { o.ExtraSpheresGrow = false; }, [](auto & o) { o.CrossFadeLimit = 0.3; }
  };
  itk::SizeValueType matchings = morph->GetNumberOfMatchings();
  for (const auto & change : matchingChanges)
  {
    itk::MatchingOptions changed = matching;
    change(changed);
    morph->SetMatchingOptions(changed);
    MorphAt(morph, 0.5);
    EXPECT_EQ(morph->GetNumberOfMatchings(), ++matchings);
  }
  morph->SetMatchingOptions(matching);
  morph->SetRenderMode(itk::UnionOfSpheresRenderMode::CorrespondenceField);
  MorphAt(morph, 0.5);
  itk::CorrespondenceFieldOptions field = morph->GetFieldOptions();
  field.Iterations = 5;
  morph->SetFieldOptions(field);
  MorphAt(morph, 0.5);
  EXPECT_EQ(morph->GetNumberOfMatchings(), matchings + 2);
  EXPECT_EQ(morph->GetNumberOfModelBuilds(), builds);
}

TEST(UnionOfSpheresMorph, SameOutputForAnyThreadCount)
{
  const auto     a = ReadInput("RatLungSlice1.mha");
  const auto     b = ReadInput("RatLungSlice2.mha");
  Image::Pointer frames[2];
  for (unsigned int threads = 1; threads <= 2; ++threads)
  {
    auto morph = Morph::New();
    morph->SetInput1(a);
    morph->SetInput2(b);
    morph->SetNumberOfWorkUnits(threads);
    frames[threads - 1] = MorphAt(morph, 0.3);
  }
  EXPECT_EQ(MaximumDifference(frames[0], frames[1]), 0.0);
}

/** The share of the brightness of `region` of `image` that lies farther than `reach` from every
 * one of `centres` (x, y): what is left behind or smeared. */
double
StrayBrightness(const Image * image, const Image::RegionType & region,
                const std::vector<std::array<double, 2>> & centres, double reach)
{
  double total = 0;
  double stray = 0;
  for (itk::ImageRegionConstIteratorWithIndex<Image> it(image, region); !it.IsAtEnd(); ++it)
  {
    total += it.Get();
    bool near = false;
    for (const auto & c : centres)
    {
      near = near || std::hypot(it.GetIndex()[0] - c[0], it.GetIndex()[1] - c[1]) <= reach;
    }
    stray += near ? 0.0 : it.Get();
  }
  return total > 0 ? stray / total : 0.0;
}

TEST(UnionOfSpheresMorph, MovingDiscStaysOneDisc)
{
  const double radius = 15;
  const auto   a = MakeDiscs({ { radius, 40, 32 } });
  const auto   b = MakeDiscs({ { radius, 80, 32 } });
  const auto   morph = LargeMotionMorph(a, b);
  const auto   middle = MorphAt(morph, 0.5);
  const auto   blobs = FindBlobs(middle, 100.0f);
  std::cout << "disc at t = 0.5: " << blobs.Count << " blob, area " << blobs.Area << ", centroid (" << blobs.X << ", "
            << blobs.Y << "), share of the brightness farther than 2 px from the disc: "
            << StrayBrightness(middle, middle->GetLargestPossibleRegion(), { { 60, 32 } }, radius + 2) << std::endl;
  EXPECT_EQ(blobs.Count, 1u);
  EXPECT_NEAR(blobs.X, 60.0, 1.0);
  EXPECT_NEAR(blobs.Y, 32.0, 1.0);
  const double discArea = FindBlobs(a, 100.0f).Area;
  EXPECT_NEAR(blobs.Area, discArea, 0.05 * discArea);

  // A plain blend gives two half-bright discs instead: nothing above half, two above a quarter.
  const auto blend = Blend(a, b, 0.5);
  EXPECT_EQ(FindBlobs(blend, 100.0f).Count, 0u);
  EXPECT_EQ(FindBlobs(blend, 50.0f).Count, 2u);
}

/** The part of `image` inside `region`, as an image of its own. */
Image::Pointer
Crop(const Image * image, const Image::RegionType & region)
{
  auto part = Image::New();
  part->SetRegions(region);
  part->Allocate();
  for (itk::ImageRegionConstIterator<Image> it(image, region); !it.IsAtEnd(); ++it)
  {
    part->SetPixel(it.GetIndex(), it.Get());
  }
  return part;
}

/** Pixels of `region` of `image` strictly between `low` and `high`. */
unsigned int
CountBetween(const Image * image, const Image::RegionType & region, float low, float high)
{
  unsigned int count = 0;
  for (itk::ImageRegionConstIterator<Image> it(image, region); !it.IsAtEnd(); ++it)
  {
    count += it.Get() > low && it.Get() < high;
  }
  return count;
}

TEST(UnionOfSpheresMorph, ApproachingBlobsNeverMergeAndGrowingBlobGrowsGradually)
{
  // Two small blobs (radius 3) 30 px apart come to 12 px apart; a third one grows from radius 4
  // to 8. A height scale about the blobs' size keeps each blob a few round spheres.
  const auto                   a = MakeDiscs({ { 3, 30, 20 }, { 3, 60, 20 }, { 4, 64, 48 } });
  const auto                   b = MakeDiscs({ { 3, 39, 20 }, { 3, 51, 20 }, { 8, 64, 48 } });
  const auto                   morph = LargeMotionMorph(a, b);
  itk::HeightFieldModelOptions model = morph->GetModelOptions();
  model.HeightScale = 4;
  morph->SetModelOptions(model);
  const Image::RegionType pair({ { 0, 0 } }, { { 128, 32 } });
  const Image::RegionType left({ { 0, 0 } }, { { 45, 32 } });
  const Image::RegionType right({ { 45, 0 } }, { { 83, 32 } });
  const Image::RegionType lower({ { 0, 32 } }, { { 128, 32 } });
  const double            startArea = FindBlobs(Crop(a, lower), 100.0f).Area;
  const double            endArea = FindBlobs(Crop(b, lower), 100.0f).Area;
  double                  previousArea = startArea;
  double                  worstStray = 0;
  std::ostringstream      growth;
  unsigned int            crossFadeHalo = 0;
  for (unsigned int i = 1; i < 10; ++i)
  {
    const double t = i / 10.0;
    const auto   frame = MorphAt(morph, t);
    // Never one blob: something bright on each side of the midline, nothing bright across it.
    const auto leftBlobs = FindBlobs(Crop(frame, left), 100.0f);
    const auto rightBlobs = FindBlobs(Crop(frame, right), 100.0f);
    EXPECT_GE(leftBlobs.Count, 1u) << "t = " << t;
    EXPECT_GE(rightBlobs.Count, 1u) << "t = " << t;
    EXPECT_EQ(FindBlobs(Crop(frame, pair), 100.0f).Count, leftBlobs.Count + rightBlobs.Count) << "t = " << t;
    // Each side's bright mass moves along the straight path, and almost nothing is left behind
    // (a plain blend would leave a fading copy where each blob started).
    const double expectedLeft = 30 + 9 * t;
    const double expectedRight = 60 - 9 * t;
    EXPECT_NEAR(leftBlobs.X, expectedLeft, 0.75) << "t = " << t;
    EXPECT_NEAR(rightBlobs.X, expectedRight, 0.75) << "t = " << t;
    const double stray = StrayBrightness(frame, pair, { { expectedLeft, 20 }, { expectedRight, 20 } }, 4.5);
    worstStray = std::max(worstStray, stray);
    const auto growing = FindBlobs(Crop(frame, lower), 100.0f);
    EXPECT_EQ(growing.Count, 1u) << "t = " << t;
    EXPECT_GE(growing.Area, previousArea - 2.0) << "t = " << t;
    // Growing, not cross-fading: the area follows a radius that grows linearly, and only a rim about
    // a pixel wide is half bright (a cross-fade turns the whole new ring half bright at once).
    const double idealArea = std::pow((1 - t) * std::sqrt(startArea) + t * std::sqrt(endArea), 2);
    const auto   halo = CountBetween(frame, lower, 25.0f, 175.0f);
    growth << " " << growing.Area << " (" << idealArea << ", halo " << halo << ")";
    EXPECT_NEAR(growing.Area, idealArea, 12.0) << "t = " << t;
    EXPECT_LE(halo, 70u) << "t = " << t;
    previousArea = growing.Area;
    if (i == 5)
    {
      // Without the re-pairing of cross-fades, the blob's new ring is paired with the dark ground
      // it covers and fades in: half bright all round at t = 0.5.
      const itk::MatchingOptions matching = morph->GetMatchingOptions();
      itk::MatchingOptions       noLimit = matching;
      noLimit.CrossFadeLimit = 0.0;
      morph->SetMatchingOptions(noLimit);
      crossFadeHalo = CountBetween(MorphAt(morph, t), lower, 25.0f, 175.0f);
      morph->SetMatchingOptions(matching);
    }
  }
  std::cout << "growing blob: area above half brightness (radius growing linearly), pixels between an eighth "
               "and seven eighths of its brightness:"
            << growth.str() << "; the halo at t = 0.5 without the re-pairing: " << crossFadeHalo << std::endl;
  EXPECT_GT(crossFadeHalo, 80u);
  std::cout << "worst share of the blobs' brightness away from their path: " << worstStray << std::endl;
  EXPECT_LT(worstStray, 0.12);
  EXPECT_GT(previousArea, startArea + 0.8 * (endArea - startArea)); // at t = 0.9
}

/** `image` turned by `degrees` about its centre (ITK's resampling, linear). */
Image::Pointer
Turned(const Image * image, double degrees)
{
  const auto                      transform = itk::Euler2DTransform<double>::New();
  const auto                      size = image->GetLargestPossibleRegion().GetSize();
  itk::ContinuousIndex<double, 2> middle;
  middle[0] = 0.5 * (static_cast<double>(size[0]) - 1.0);
  middle[1] = 0.5 * (static_cast<double>(size[1]) - 1.0);
  Image::PointType centre;
  image->TransformContinuousIndexToPhysicalPoint(middle, centre);
  transform->SetCenter(centre);
  transform->SetAngle(degrees * Pi / 180.0);
  const auto resample = itk::ResampleImageFilter<Image, Image>::New();
  resample->SetInput(image);
  resample->SetTransform(transform);
  resample->SetOutputParametersFromImage(image);
  resample->Update();
  return resample->GetOutput();
}

/** PSNR of `image` against `truth`, peak = the truth's range. */
double
PeakSignalToNoise(const Image * image, const Image * truth)
{
  double                               squared = 0.0;
  double                               low = std::numeric_limits<double>::max();
  double                               high = std::numeric_limits<double>::lowest();
  double                               count = 0.0;
  itk::ImageRegionConstIterator<Image> it(image, image->GetLargestPossibleRegion());
  for (itk::ImageRegionConstIterator<Image> ground(truth, truth->GetLargestPossibleRegion()); !ground.IsAtEnd();
       ++ground, ++it)
  {
    squared += std::pow(static_cast<double>(it.Get()) - ground.Get(), 2);
    low = std::min(low, static_cast<double>(ground.Get()));
    high = std::max(high, static_cast<double>(ground.Get()));
    ++count;
  }
  return 10.0 * std::log10((high - low) * (high - low) / (squared / count));
}

TEST(UnionOfSpheresMorph, DefaultCarriesADiscFartherThanItsSize)
{
  // A disc of radius 15 moves 40 px: a plain blend shows two half-bright discs; the default (the
  // motion of the matched spheres, with no large-motion settings) puts one disc half-way.
  const auto a = MakeDiscs({ { 15, 44, 64 } }, 200.0f, 128);
  const auto b = MakeDiscs({ { 15, 84, 64 } }, 200.0f, 128);
  auto       morph = Morph::New();
  morph->SetInput1(a);
  morph->SetInput2(b);
  const auto middle = MorphAt(morph, 0.5);
  const auto blobs = FindBlobs(middle, 100.0f);
  std::cout << "disc at t = 0.5 (field): " << blobs.Count << " blob, area " << blobs.Area << ", centroid (" << blobs.X
            << ", " << blobs.Y << ")" << std::endl;
  EXPECT_EQ(blobs.Count, 1u);
  EXPECT_NEAR(blobs.X, 64.0, 1.0);
  EXPECT_NEAR(blobs.Y, 64.0, 1.0);
  const double discArea = FindBlobs(a, 100.0f).Area;
  EXPECT_NEAR(blobs.Area, discArea, 0.05 * discArea);
  EXPECT_EQ(MaximumDifference(MorphAt(morph, 0.0), a), 0.0);
  EXPECT_EQ(MaximumDifference(MorphAt(morph, 1.0), b), 0.0);
}

TEST(UnionOfSpheresMorph, RotatedCopyMorphsThroughTheHalfTurn)
{
  // The brain slice into its copy turned 30 degrees: by default the frame at t = 0.5 is close to
  // the copy turned 15 degrees, where a cross-dissolve is far off.
  const auto brain = ReadInput("BrainProtonDensitySliceBorder20.png");
  const auto turned = Turned(brain, 30.0);
  const auto halfTurned = Turned(brain, 15.0);
  auto       morph = Morph::New();
  morph->SetInput1(brain);
  morph->SetInput2(turned);
  const double field = PeakSignalToNoise(MorphAt(morph, 0.5), halfTurned);
  const double dissolve = PeakSignalToNoise(Blend(brain, turned, 0.5), halfTurned);
  std::cout << "brain turned 30 degrees, t = 0.5 against the half turn: " << field << " dB (cross-dissolve " << dissolve
            << " dB)" << std::endl;
  EXPECT_GE(field, 35.0);
  EXPECT_LT(dissolve, 20.0);
}

TEST(UnionOfSpheresMorph, EightBlobsTurnedAndSqueezedStaySeparate)
{
  // Two rows of four blobs (radius 4, 20 px apart), turned 20 degrees and squeezed to 80% across
  // the rows: every frame shows eight separate blobs, none merged and none lost.
  std::vector<std::array<double, 3>> before;
  std::vector<std::array<double, 3>> after;
  const double                       angle = 20.0 * Pi / 180.0;
  for (int row = 0; row < 2; ++row)
  {
    for (int column = 0; column < 4; ++column)
    {
      const double x = 20.0 * column - 30.0;
      const double y = 20.0 * row - 10.0;
      before.push_back({ 4, 64 + x, 64 + y });
      const double sx = 0.8 * x;
      after.push_back(
        { 4, 64 + std::cos(angle) * sx - std::sin(angle) * y, 64 + std::sin(angle) * sx + std::cos(angle) * y });
    }
  }
  auto morph = Morph::New();
  morph->SetInput1(MakeDiscs(before, 200.0f, 128));
  morph->SetInput2(MakeDiscs(after, 200.0f, 128));
  for (unsigned int i = 0; i <= 10; ++i)
  {
    EXPECT_EQ(FindBlobs(MorphAt(morph, i / 10.0), 100.0f).Count, 8u) << "t = " << i / 10.0;
  }
}

TEST(UnionOfSpheresMorph, MismatchedGridsThrowUnlessResampling)
{
  const auto         a = MakeDiscs({ { 10, 40, 32 } });
  const auto         b = MakeDiscs({ { 10, 50, 32 } });
  Image::SpacingType spacing;
  spacing[0] = 1.0;
  spacing[1] = 1.25;
  b->SetSpacing(spacing);
  auto morph = Morph::New();
  morph->SetInput1(a);
  morph->SetInput2(b);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(MorphAt(morph, 0.5)); },
                                                              "lie on different grids");
  morph->ResampleInput2On();
  const auto frame = MorphAt(morph, 1.0);
  EXPECT_EQ(frame->GetSpacing(), a->GetSpacing());
  EXPECT_EQ(frame->GetLargestPossibleRegion(), a->GetLargestPossibleRegion());

  const auto nan = MakeDiscs({ { 10, 40, 32 } });
  nan->SetPixel({ { 3, 3 } }, std::numeric_limits<float>::quiet_NaN());
  auto bad = Morph::New();
  bad->SetInput1(a);
  bad->SetInput2(nan);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(MorphAt(bad, 0.5)); },
                                                              "pixel [3, 3] is not finite");

  morph->SetOcclusionMargin(-1.0);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(MorphAt(morph, 0.5)); },
                                                              "OcclusionMargin must be >= 0");
}

TEST(UnionOfSpheresMorph, ColourDiscMovesWithItsChannelsInRegister)
{
  // An orange disc on a blue ground moves 40 px: the motion comes from the luminance and every
  // channel follows it, so the disc arrives half-way whole and keeps its colour, with no fringe.
  using Colour = itk::RGBPixel<unsigned char>;
  using ColourImage = itk::Image<Colour, 2>;
  const auto paint = [](double centreX) {
    auto image = ColourImage::New();
    image->SetRegions(ColourImage::SizeType{ { 128, 128 } });
    image->Allocate();
    for (itk::ImageRegionIterator<ColourImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      const bool inside = std::hypot(it.GetIndex()[0] - centreX, it.GetIndex()[1] - 64.0) <= 15.0;
      Colour     pixel;
      pixel[0] = inside ? 230 : 10;
      pixel[1] = inside ? 140 : 40;
      pixel[2] = inside ? 20 : 120;
      it.Set(pixel);
    }
    return image;
  };
  const auto a = paint(44.0);
  const auto b = paint(84.0);
  auto       morph = itk::UnionOfSpheresColorMorphImageFilter<ColourImage>::New();
  morph->SetInput1(a);
  morph->SetInput2(b);
  const auto frameAt = [&morph](double t) {
    morph->SetT(t);
    morph->Update();
    ColourImage::Pointer frame = morph->GetOutput();
    frame->DisconnectPipeline();
    return frame;
  };
  const auto middle = frameAt(0.5);
  // Each channel seen alone as a grey image: one disc, half-way, of the disc's size.
  const double discArea = 709.0;
  for (unsigned int c = 0; c < 3; ++c)
  {
    auto channel = Image::New();
    channel->SetRegions(middle->GetLargestPossibleRegion());
    channel->Allocate();
    itk::ImageRegionConstIterator<ColourImage> in(middle, middle->GetLargestPossibleRegion());
    for (itk::ImageRegionIterator<Image> out(channel, channel->GetLargestPossibleRegion()); !out.IsAtEnd(); ++out, ++in)
    {
      // Distance from the ground towards the disc's colour, 0 to 200.
      const double ground = c == 0 ? 10 : (c == 1 ? 40 : 120);
      const double disc = c == 0 ? 230 : (c == 1 ? 140 : 20);
      out.Set(static_cast<float>(200.0 * (in.Get()[c] - ground) / (disc - ground)));
    }
    const auto blobs = FindBlobs(channel, 100.0f);
    std::cout << "colour disc, channel " << c << " at t = 0.5: " << blobs.Count << " blob, area " << blobs.Area
              << ", centroid (" << blobs.X << ", " << blobs.Y << ")" << std::endl;
    EXPECT_EQ(blobs.Count, 1u) << "channel " << c;
    EXPECT_NEAR(blobs.X, 64.0, 1.0) << "channel " << c;
    EXPECT_NEAR(blobs.Y, 64.0, 1.0) << "channel " << c;
    EXPECT_NEAR(blobs.Area, discArea, 0.05 * discArea) << "channel " << c;
  }
  const Colour centre = middle->GetPixel({ { 64, 64 } });
  EXPECT_EQ(centre[0], 230);
  EXPECT_EQ(centre[1], 140);
  EXPECT_EQ(centre[2], 20);
  // The ends give back the inputs, and the unions are built once for all three frames.
  const auto                                 first = frameAt(0.0);
  const auto                                 last = frameAt(1.0);
  itk::ImageRegionConstIterator<ColourImage> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<ColourImage> ib(b, b->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<ColourImage> i0(first, first->GetLargestPossibleRegion());
  unsigned int                               differing = 0;
  for (itk::ImageRegionConstIterator<ColourImage> i1(last, last->GetLargestPossibleRegion()); !i1.IsAtEnd();
       ++ia, ++ib, ++i0, ++i1)
  {
    differing += (i0.Get() != ia.Get()) + (i1.Get() != ib.Get());
  }
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(morph->GetModifiableMorph()->GetNumberOfModelBuilds(), 1u);

  morph->GetModifiableMorph()->SetRenderMode(itk::UnionOfSpheresRenderMode::PixelTracking);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(frameAt(0.5)); }, "the inner morph filter renders by pixel tracking, which has no motion");
}

TEST(UnionOfSpheresMorph, BasicObjectMethodsPrintEveryOption)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(Morph::New().GetPointer(),
                                               "UnionOfSpheresMorphImageFilter",
                                               "UnionOfSpheresTwoImageFilter",
                                               { "T: ",
                                                 "ModelOptions: HeightScale",
                                                 "BottomSampleStride",
                                                 "MatchingOptions: PositionWeight",
                                                 "NormalizeLengths",
                                                 "RenderMode: ",
                                                 "FieldOptions: FitSigma",
                                                 "OcclusionMargin: ",
                                                 "ResampleInput2: " });
  using ColourImage = itk::Image<itk::RGBPixel<unsigned char>, 2>;
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresColorMorphImageFilter<ColourImage>::New().GetPointer(),
    "UnionOfSpheresColorMorphImageFilter",
    "UnionOfSpheresTwoImageFilter",
    { "T: ", "Morph:" });
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresMatcher<itk::UnionOfSpheres<double, 3>>::New().GetPointer(),
    "UnionOfSpheresMatcher",
    "Object",
    { "MatchingOptions: PositionWeight", "CrossFadeLimit", "Alignment: " });
}

TEST(UnionOfSpheresInterpolation, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(
    itk::UnionOfSpheresInterpolator<itk::UnionOfSpheres<double, 2>>::New().GetPointer(),
    "UnionOfSpheresInterpolator",
    "Object",
    { "RadiusInterpolation", "UseFeatureRotations" });
}

namespace
{
/** A 64 x 64 plane with a Gaussian blob (sigma 5 px, peak 200) centred at (cx, cy). */
itk::PlaneImage
BlobPlane(double cx, double cy)
{
  itk::PlaneImage plane;
  plane.Width = 64;
  plane.Height = 64;
  plane.Pixels.resize(64 * 64);
  for (itk::SizeValueType y = 0; y < 64; ++y)
  {
    for (itk::SizeValueType x = 0; x < 64; ++x)
    {
      const double dx = static_cast<double>(x) - cx;
      const double dy = static_cast<double>(y) - cy;
      plane.Pixels[x + 64 * y] = static_cast<float>(200.0 * std::exp(-(dx * dx + dy * dy) / 50.0));
    }
  }
  return plane;
}

/** A 64 x 64 field of one displacement everywhere. */
itk::PlaneField
ConstantField(float x, float y)
{
  itk::PlaneField field;
  field.Width = 64;
  field.Height = 64;
  field.X.assign(64 * 64, x);
  field.Y.assign(64 * 64, y);
  return field;
}
} // namespace

TEST(UnionOfSpheresCorrespondenceField, RefinementRecoversAShiftFromNoMotion)
{
  // B is A moved by (2, -1) px: about the blob the midpoint field is that move.
  const itk::PlaneImage           a = BlobPlane(30.0, 33.0);
  const itk::PlaneImage           b = BlobPlane(32.0, 32.0);
  itk::PlaneField                 field = ConstantField(0.0f, 0.0f);
  itk::CorrespondenceFieldOptions options;
  options.Levels = 2;
  options.Iterations = 50;
  itk::RefineCorrespondenceField(a, b, options, field);
  const std::size_t centre = 31 + 64 * 32;
  EXPECT_NEAR(field.X[centre], 2.0, 0.15);
  EXPECT_NEAR(field.Y[centre], -1.0, 0.15);
}

TEST(UnionOfSpheresCorrespondenceField, TryStillStartDropsAStartThatIsFartherOffThanNoMotion)
{
  // Two equal images and a start 3 px off everywhere: the still start explains them exactly, so
  // with TryStillStart the field ends near zero; without, the flat parts keep the wrong start.
  const itk::PlaneImage           image = BlobPlane(32.0, 32.0);
  itk::CorrespondenceFieldOptions options;
  options.Levels = 2;
  itk::PlaneField kept = ConstantField(3.0f, 0.0f);
  itk::RefineCorrespondenceField(image, image, options, kept);
  options.TryStillStart = true;
  itk::PlaneField tried = ConstantField(3.0f, 0.0f);
  itk::RefineCorrespondenceField(image, image, options, tried);
  double keptMean = 0.0;
  double triedLargest = 0.0;
  for (std::size_t p = 0; p < tried.X.size(); ++p)
  {
    keptMean += std::hypot(kept.X[p], kept.Y[p]) / static_cast<double>(kept.X.size());
    triedLargest = std::max(triedLargest, std::hypot(static_cast<double>(tried.X[p]), static_cast<double>(tried.Y[p])));
  }
  EXPECT_GT(keptMean, 1.0);
  EXPECT_LT(triedLargest, 1e-6);
}

TEST(UnionOfSpheresCorrespondenceField, TryStillStartKeepsAStartThatExplainsAFarMove)
{
  // A bright bar 2 px wide moved 8 px, four times its width: from no motion the refinement finds
  // no overlap to pull on; the right start explains the images far better, so it is kept.
  const auto bar = [](itk::SizeValueType left) {
    itk::PlaneImage plane = BlobPlane(0.0, 0.0);
    std::fill(plane.Pixels.begin(), plane.Pixels.end(), 0.0f);
    for (itk::SizeValueType y = 8; y < 56; ++y)
    {
      plane.Pixels[left + 64 * y] = 200.0f;
      plane.Pixels[left + 1 + 64 * y] = 200.0f;
    }
    return plane;
  };
  const itk::PlaneImage           a = bar(24);
  const itk::PlaneImage           b = bar(32);
  itk::CorrespondenceFieldOptions options;
  options.Levels = 2;
  options.TryStillStart = true;
  itk::PlaneField fromStart = ConstantField(8.0f, 0.0f);
  itk::RefineCorrespondenceField(a, b, options, fromStart);
  itk::PlaneField fromStill = ConstantField(0.0f, 0.0f);
  itk::RefineCorrespondenceField(a, b, options, fromStill);
  const std::size_t middle = 29 + 64 * 32; // between the bar in A and in B
  EXPECT_NEAR(fromStart.X[middle], 8.0, 0.5);
  EXPECT_LT(std::abs(fromStill.X[middle]), 2.0);
}

TEST(UnionOfSpheresCorrespondenceField, FinestFieldSigmaLimitsOnlyTheFinestLevel)
{
  // One level: the limit is the smoothing there, so a limit of 2 px gives what FieldSigma 2 gives.
  const itk::PlaneImage           a = BlobPlane(30.0, 33.0);
  const itk::PlaneImage           b = BlobPlane(32.0, 32.0);
  itk::CorrespondenceFieldOptions options;
  options.Levels = 1;
  options.FieldSigma = 6.0;
  options.FinestFieldSigma = 2.0;
  itk::PlaneField limited = ConstantField(0.0f, 0.0f);
  itk::RefineCorrespondenceField(a, b, options, limited);
  options.FieldSigma = 2.0;
  options.FinestFieldSigma = 0.0;
  itk::PlaneField plain = ConstantField(0.0f, 0.0f);
  itk::RefineCorrespondenceField(a, b, options, plain);
  EXPECT_EQ(limited.X, plain.X);
  EXPECT_EQ(limited.Y, plain.Y);
  // A limit above FieldSigma changes nothing.
  options.FinestFieldSigma = 5.0;
  itk::PlaneField above = ConstantField(0.0f, 0.0f);
  itk::RefineCorrespondenceField(a, b, options, above);
  EXPECT_EQ(above.X, plain.X);
}
