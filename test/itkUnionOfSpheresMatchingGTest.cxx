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
// Matching: feature distance and rotation, moments alignment, translated and shuffled copies,
// determinism, bad input.

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkImageFileReader.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "itkUnionOfSpheresMatcher.h"
#include "itkUnionOfSpheresSimplifyFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace
{
using ImageType = itk::Image<float, 2>;
using SpheresType = itk::UnionOfSpheres<double, 3>;
using MatcherType = itk::UnionOfSpheresMatcher<SpheresType>;
using VectorType = SpheresType::PointType::VectorType;

/** RatLungSlice1 as a union of spheres simplified at 0.65 (about a thousand spheres). */
SpheresType::Pointer
LungSpheres()
{
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/RatLungSlice1.mha");
  auto builder = itk::ImageToUnionOfSpheresFilter<ImageType, SpheresType>::New();
  builder->SetInput(reader->GetOutput());
  auto simplifier = itk::UnionOfSpheresSimplifyFilter<SpheresType>::New();
  simplifier->SetInput(builder->GetOutput());
  simplifier->SetTargetNumberOfSpheres(1500);
  simplifier->Update();
  SpheresType::Pointer out = simplifier->GetOutput();
  out->DisconnectPipeline();
  return out;
}

/** A copy whose sphere i is input sphere order[i], moved by `shift`, neighbour lists remapped (to
 * the spheres it keeps). */
SpheresType::Pointer
Copy(const SpheresType * input, const std::vector<itk::SizeValueType> & order, const VectorType & shift)
{
  std::vector<itk::SizeValueType> newIndex(input->GetNumberOfSpheres(), itk::SpherePair::None);
  for (itk::SizeValueType i = 0; i < order.size(); ++i)
  {
    newIndex[order[i]] = i;
  }
  auto                          copy = SpheresType::New();
  itk::UnionOfSpheresIndexLists neighbors;
  for (const auto s : order)
  {
    copy->AddSphere(input->GetCenter(s) + shift, input->GetRadius(s));
    neighbors.StartList();
    for (const auto t : input->GetNeighbors()[s])
    {
      if (newIndex[t] != itk::SpherePair::None)
      {
        neighbors.Append(newIndex[t]);
      }
    }
  }
  copy->SetNeighbors(neighbors);
  return copy;
}

std::vector<itk::SizeValueType>
Identity(itk::SizeValueType n)
{
  std::vector<itk::SizeValueType> order(n);
  std::iota(order.begin(), order.end(), itk::SizeValueType{ 0 });
  return order;
}

/** Angle of the rotation a * b^T, degrees. */
double
AngleBetween(const double * a, const double * b, unsigned int d)
{
  double trace = 0.0;
  for (unsigned int i = 0; i < d; ++i)
  {
    for (unsigned int k = 0; k < d; ++k)
    {
      trace += a[i * d + k] * b[i * d + k];
    }
  }
  const double c = d == 3 ? (trace - 1.0) / 2.0 : trace / 2.0;
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / UnionOfSpheresTest::Pi;
}
} // namespace

TEST(SphereFeatures, RotatedCopyHasDistanceZeroAndTheRotation)
{
  const double pi = UnionOfSpheresTest::Pi;
  // Rz(60) Ry(-35) Rx(20)
  const double ax = 20 * pi / 180, ay = -35 * pi / 180, az = 60 * pi / 180;
  const double rx[9] = { 1, 0, 0, 0, std::cos(ax), -std::sin(ax), 0, std::sin(ax), std::cos(ax) };
  const double ry[9] = { std::cos(ay), 0, std::sin(ay), 0, 1, 0, -std::sin(ay), 0, std::cos(ay) };
  const double rz[9] = { std::cos(az), -std::sin(az), 0, std::sin(az), std::cos(az), 0, 0, 0, 1 };
  const auto   multiply = [](const double * p, const double * q, double * out) {
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        out[i * 3 + j] = 0.0;
        for (int k = 0; k < 3; ++k)
        {
          out[i * 3 + j] += p[i * 3 + k] * q[k * 3 + j];
        }
      }
    }
  };
  double ryx[9], r[9];
  multiply(ry, rx, ryx);
  multiply(rz, ryx, r);
  std::mt19937                           random(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double                                 tips[12], rotated[12];
  for (double & t : tips)
  {
    t = uniform(random);
  }
  for (int k = 0; k < 4; ++k)
  {
    for (int i = 0; i < 3; ++i)
    {
      rotated[k * 3 + i] = r[i * 3] * tips[k * 3] + r[i * 3 + 1] * tips[k * 3 + 1] + r[i * 3 + 2] * tips[k * 3 + 2];
    }
  }
  double found[9];
  EXPECT_NEAR(itk::FeatureDistance(3, tips, rotated, found), 0.0, 1e-9);
  EXPECT_LT(AngleBetween(found, r, 3), 0.5);
  // A different feature is at a positive distance.
  rotated[0] += 0.5;
  EXPECT_GT(itk::FeatureDistance(3, tips, rotated, nullptr), 0.1);

  // 2D: a rotation by 40 degrees.
  const double c = std::cos(40 * pi / 180), s = std::sin(40 * pi / 180);
  const double r2[4] = { c, -s, s, c };
  double       tips2[8], rotated2[8], found2[4];
  for (double & t : tips2)
  {
    t = uniform(random);
  }
  for (int k = 0; k < 4; ++k)
  {
    rotated2[2 * k] = c * tips2[2 * k] - s * tips2[2 * k + 1];
    rotated2[2 * k + 1] = s * tips2[2 * k] + c * tips2[2 * k + 1];
  }
  EXPECT_NEAR(itk::FeatureDistance(2, tips2, rotated2, found2), 0.0, 1e-9);
  EXPECT_LT(AngleBetween(found2, r2, 2), 0.5);
}

TEST(SphereFeatures, BranchesFollowTheRadiusGradient)
{
  // A sphere with one larger neighbour 2 away (gradient +1/2) and one equal neighbour.
  itk::SphereArrays spheres;
  spheres.Dimension = 2;
  spheres.Centers = { 0, 0, 2, 0, 0, 3 };
  spheres.Radii = { 1, 2, 1 };
  itk::UnionOfSpheresIndexLists neighbors;
  neighbors.StartList();
  neighbors.Append(1);
  neighbors.Append(2);
  neighbors.StartList();
  neighbors.StartList();
  const auto   tips = itk::ComputeSphereFeatures(spheres, neighbors);
  const double pi = UnionOfSpheresTest::Pi;
  EXPECT_NEAR(tips[0], 1.0 + 2.0 / pi * std::atan(0.5), 1e-12); // largest neighbour first, along +x
  EXPECT_NEAR(tips[1], 0.0, 1e-12);
  EXPECT_NEAR(tips[3], 1.0, 1e-12); // equal radius: length 1, along +y
  for (int k = 4; k < 8; ++k)
  {
    EXPECT_EQ(tips[k], 0.0) << "missing neighbours are branches of length 0";
  }
  EXPECT_EQ(tips[8], 0.0) << "a sphere without neighbours has an empty feature";
}

TEST(UnionOfSpheresMatcher, TranslatedCopyIsMatchedToItself)
{
  const auto a = LungSpheres();
  VectorType shift;
  shift[0] = 13.0;
  shift[1] = 17.0;
  shift[2] = 0.0;
  const auto b = Copy(a, Identity(a->GetNumberOfSpheres()), shift);
  auto       matcher = MatcherType::New();
  matcher->SetSpheresA(a);
  matcher->SetSpheresB(b);
  matcher->SetAlignment(MatcherType::AlignmentMode::Moments);
  matcher->Compute();
  const auto & matching = matcher->GetMatching();
  ASSERT_EQ(matching.Pairs.size(), a->GetNumberOfSpheres());
  itk::SizeValueType same = 0;
  for (const auto & pair : matching.Pairs)
  {
    same += pair.A == pair.B;
  }
  EXPECT_GE(same, 0.99 * a->GetNumberOfSpheres());
  EXPECT_NEAR(matching.Alignment.Offset[0], 13.0, 1e-6);
  EXPECT_NEAR(matching.Alignment.Offset[1], 17.0, 1e-6);
  EXPECT_NEAR(matching.MeanDisplacement, std::sqrt(13.0 * 13.0 + 17.0 * 17.0), 0.5);
}

TEST(UnionOfSpheresMatcher, ShuffledCopyGivesTheShuffle)
{
  const auto a = LungSpheres();
  auto       order = Identity(a->GetNumberOfSpheres());
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  VectorType zero;
  zero.Fill(0.0);
  const auto b = Copy(a, order, zero);
  for (const itk::SizeValueType candidates : { itk::SizeValueType{ 16 }, itk::SizeValueType{ 0 } })
  {
    auto matcher = MatcherType::New();
    matcher->SetSpheresA(a);
    matcher->SetSpheresB(b);
    itk::MatchingOptions options;
    options.CandidatesPerSphere = candidates;
    matcher->SetMatchingOptions(options);
    matcher->Compute();
    itk::SizeValueType right = 0;
    for (const auto & pair : matcher->GetMatching().Pairs)
    {
      right += order[pair.B] == pair.A;
    }
    EXPECT_EQ(right, a->GetNumberOfSpheres()) << candidates << " candidates";
    EXPECT_NEAR(matcher->GetMatching().TotalCost, 0.0, 1e-6);
  }
}

TEST(UnionOfSpheresMatcher, ExtraSpheresGrowOrFade)
{
  const auto a = LungSpheres();
  auto       order = Identity(a->GetNumberOfSpheres());
  order.resize(order.size() * 9 / 10); // B lacks a tenth of A's spheres
  VectorType zero;
  zero.Fill(0.0);
  const auto b = Copy(a, order, zero);
  for (const bool grow : { true, false })
  {
    auto matcher = MatcherType::New();
    matcher->SetSpheresA(a);
    matcher->SetSpheresB(b);
    itk::MatchingOptions options;
    options.ExtraSpheresGrow = grow;
    matcher->SetMatchingOptions(options);
    matcher->Compute();
    const auto &       pairs = matcher->GetMatching().Pairs;
    std::vector<int>   seenA(a->GetNumberOfSpheres(), 0);
    itk::SizeValueType extras = 0;
    for (const auto & pair : pairs)
    {
      ++seenA[pair.A];
      extras += pair.Extra;
      if (pair.Extra)
      {
        EXPECT_EQ(pair.B == itk::SpherePair::None, !grow);
      }
    }
    EXPECT_EQ(extras, a->GetNumberOfSpheres() - b->GetNumberOfSpheres());
    EXPECT_EQ(std::count(seenA.begin(), seenA.end(), 1), static_cast<long>(seenA.size()))
      << "every sphere of the larger model appears once";
  }
}

TEST(UnionOfSpheresMatcher, MomentsRecoverASimilarity)
{
  using LabelImage = itk::Image<unsigned char, 2>;
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/ShapeC.png");
  auto builder = itk::BinaryImageToUnionOfSpheresFilter<LabelImage>::New();
  builder->SetInput(reader->GetOutput());
  builder->SetForegroundValue(255);
  builder->Update();
  const auto   a = builder->GetOutput()->GetSphereArrays();
  const double angle = 30.0 * UnionOfSpheresTest::Pi / 180.0, scale = 1.5;
  auto         b = a;
  for (itk::SizeValueType i = 0; i < a.GetNumberOfSpheres(); ++i)
  {
    const double x = a.Centers[2 * i], y = a.Centers[2 * i + 1];
    b.Centers[2 * i] = scale * (std::cos(angle) * x - std::sin(angle) * y) + 4.0;
    b.Centers[2 * i + 1] = scale * (std::sin(angle) * x + std::cos(angle) * y) - 7.0;
    b.Radii[i] = scale * a.Radii[i];
  }
  const auto t = itk::AlignByMoments(a, b);
  EXPECT_NEAR(t.Scale, scale, 1e-9);
  EXPECT_NEAR(t.Matrix[0], scale * std::cos(angle), 1e-6);
  EXPECT_NEAR(t.Matrix[2], scale * std::sin(angle), 1e-6);
  EXPECT_NEAR(t.Offset[0], 4.0, 1e-6);
  EXPECT_NEAR(t.Offset[1], -7.0, 1e-6);
}

TEST(UnionOfSpheresMatcher, MomentsTurnASymmetricShapeTheShortWay)
{
  // A bar of circles, symmetric about both axes, and the bar turned by 60 and by 120 degrees: its
  // third moments sign no axis, so both 60 and -120 degrees align it; the shorter turn is taken.
  itk::SphereArrays bar;
  bar.Dimension = 2;
  for (int i = -10; i <= 10; ++i)
  {
    for (const double y : { -2.0, 2.0 })
    {
      bar.Centers.push_back(2.0 * i + 0.3);
      bar.Centers.push_back(y + 5.0);
      bar.Radii.push_back(2.0);
    }
  }
  for (const double degrees : { 60.0, 120.0, -150.0 })
  {
    const double angle = degrees * UnionOfSpheresTest::Pi / 180.0;
    auto         turned = bar;
    for (itk::SizeValueType i = 0; i < bar.GetNumberOfSpheres(); ++i)
    {
      const double x = bar.Centers[2 * i], y = bar.Centers[2 * i + 1];
      turned.Centers[2 * i] = std::cos(angle) * x - std::sin(angle) * y + 9.0;
      turned.Centers[2 * i + 1] = std::sin(angle) * x + std::cos(angle) * y - 3.0;
    }
    const auto   t = itk::AlignByMoments(bar, turned);
    const double found = std::atan2(t.Matrix[2], t.Matrix[0]) * 180.0 / UnionOfSpheresTest::Pi;
    // The bar maps onto itself under a half turn: 120 is reached as -60, -150 as 30.
    const double shortest = std::remainder(degrees, 180.0);
    EXPECT_NEAR(found, shortest, 1e-6) << degrees << " degrees";
  }
}

TEST(UnionOfSpheresMatcher, DeterministicForAnyThreadCount)
{
  const auto                       a = LungSpheres();
  auto                             b = Copy(a, Identity(a->GetNumberOfSpheres()), VectorType(0.7));
  std::vector<itk::SphereMatching> results;
  const auto                       before = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  for (const int threads : { 1, 2 })
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
    auto matcher = MatcherType::New();
    matcher->SetSpheresA(a);
    matcher->SetSpheresB(b);
    matcher->Compute();
    results.push_back(matcher->GetMatching());
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(before);
  ASSERT_EQ(results[0].Pairs.size(), results[1].Pairs.size());
  for (std::size_t p = 0; p < results[0].Pairs.size(); ++p)
  {
    ASSERT_EQ(results[0].Pairs[p].A, results[1].Pairs[p].A);
    ASSERT_EQ(results[0].Pairs[p].B, results[1].Pairs[p].B);
  }
  EXPECT_EQ(results[0].TotalCost, results[1].TotalCost);
}

/** Spheres (x, height, radius) on a line, with empty neighbour lists. */
SpheresType::Pointer
SpheresOnALine(const std::vector<std::array<double, 3>> & spheres)
{
  auto                          out = SpheresType::New();
  itk::UnionOfSpheresIndexLists neighbors;
  for (const auto & s : spheres)
  {
    SpheresType::PointType center;
    center[0] = s[0];
    center[1] = 0.0;
    center[2] = s[1];
    out->AddSphere(center, s[2]);
    neighbors.StartList();
  }
  out->SetNeighbors(neighbors);
  return out;
}

TEST(UnionOfSpheresMatcher, CrossFadesArePairedAnewWithPartnersOfLikeTop)
{
  // A: one tall sphere (top 6) at x = 0, ground spheres (top 1) at 2 and 6. B: tall ones at 0 and
  // 2, ground at 5. One to one, B's second tall sphere can only take A's ground sphere under it.
  const auto a = SpheresOnALine({ { { 0, 3, 3 } }, { { 2, 0.5, 0.5 } }, { { 6, 0.5, 0.5 } } });
  const auto b = SpheresOnALine({ { { 0, 3, 3 } }, { { 2, 3, 3 } }, { { 5, 0.5, 0.5 } } });
  for (const double limit : { 0.0, 0.6 })
  {
    auto matcher = MatcherType::New();
    matcher->SetSpheresA(a);
    matcher->SetSpheresB(b);
    itk::MatchingOptions options;
    options.FeatureWeight = 0.0;
    options.CandidatesPerSphere = 0;
    options.CrossFadeLimit = limit;
    matcher->SetMatchingOptions(options);
    matcher->Compute();
    std::vector<std::pair<itk::SizeValueType, itk::SizeValueType>> pairs;
    for (const auto & pair : matcher->GetMatching().Pairs)
    {
      pairs.emplace_back(pair.A, pair.B);
    }
    std::sort(pairs.begin(), pairs.end());
    using Pairs = decltype(pairs);
    if (limit == 0.0)
    {
      EXPECT_EQ(pairs, (Pairs{ { 0, 0 }, { 1, 1 }, { 2, 2 } })) << "the cross-fade of ground 1 into tall 1";
    }
    else
    {
      // Tall 1 of B grows out of A's tall sphere, A's ground 1 slides to B's ground.
      EXPECT_EQ(pairs, (Pairs{ { 0, 0 }, { 0, 1 }, { 1, 2 }, { 2, 2 } }));
    }
  }
}

TEST(UnionOfSpheresMatcher, BadInputThrows)
{
  const auto a = LungSpheres();
  const auto match = [&a](const SpheresType * b, double wp, double ws, double wf, double wz) {
    auto matcher = MatcherType::New();
    matcher->SetSpheresA(a);
    matcher->SetSpheresB(b);
    itk::MatchingOptions options;
    options.PositionWeight = wp;
    options.RadiusWeight = ws;
    options.FeatureWeight = wf;
    options.HeightWeight = wz;
    matcher->SetMatchingOptions(options);
    matcher->Compute();
  };
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(match(SpheresType::New(), 1, 1, 1, 1)); },
    "MatchSpheres: the union of spheres is empty"); // empty model
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(match(a, -1, 1, 1, 1)); },
    "MatchSpheres: weights must be finite and >= 0"); // negative weight
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(match(a, 0, 0, 0, 0)); },
                                                              "MatchSpheres: all weights are 0"); // all weights zero
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(match(a, std::numeric_limits<double>::quiet_NaN(), 1, 1, 1)); },
    "MatchSpheres: weights must be finite and >= 0"); // NaN weight
  auto                   nan = Copy(a, Identity(a->GetNumberOfSpheres()), VectorType(0.0));
  SpheresType::PointType bad;
  bad.Fill(std::numeric_limits<double>::quiet_NaN());
  nan->GetPoints()->SetElement(3, bad);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(match(nan, 1, 1, 1, 1)); },
                                                              "MatchSpheres: a centre is not finite"); // NaN centre
  auto noNeighbors = SpheresType::New();
  noNeighbors->AddSphere(bad, 1.0);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(match(noNeighbors, 1, 1, 1, 1)); },
    "a union of 1 spheres has no neighbour lists"); // no neighbour lists
  auto matcher = MatcherType::New();
  matcher->SetSpheresA(a);
  matcher->SetSpheresB(a);
  itk::MatchingOptions options;
  options.CrossFadeLimit = 1.5;
  matcher->SetMatchingOptions(options);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(matcher->Compute()); },
    "MatchSpheres: CrossFadeLimit must be in [0, 1]"); // cross-fade limit above 1
}

TEST(UnionOfSpheresMatching, NearestCandidatesAreTheExactNearestTiesByIndex)
{
  // Points on a coarse lattice, so that many distances tie; every dimension, k below and above n.
  std::mt19937                       random(7);
  std::uniform_int_distribution<int> lattice(0, 6);
  for (unsigned int dimension = 1; dimension <= 4; ++dimension)
  {
    std::vector<double> points(300 * dimension);
    std::vector<double> queries(120 * dimension);
    for (auto * set : { &points, &queries })
    {
      for (auto & x : *set)
      {
        x = 0.5 * lattice(random);
      }
    }
    for (const itk::SizeValueType k : { 1, 7, 400 })
    {
      const auto        found = itk::NearestCandidates(dimension, queries, points, k, false);
      const auto        guaranteed = itk::NearestCandidates(dimension, queries, points, k, true);
      const auto        expectedCount = std::min<itk::SizeValueType>(k, 300);
      std::vector<bool> partnerUsed(300, false);
      for (itk::SizeValueType q = 0; q < 120; ++q)
      {
        std::vector<std::pair<double, itk::SizeValueType>> all;
        for (itk::SizeValueType p = 0; p < 300; ++p)
        {
          double d2 = 0.0;
          for (unsigned int d = 0; d < dimension; ++d)
          {
            d2 += (queries[q * dimension + d] - points[p * dimension + d]) *
                  (queries[q * dimension + d] - points[p * dimension + d]);
          }
          all.emplace_back(d2, p);
        }
        std::sort(all.begin(), all.end());
        ASSERT_EQ(found.Offsets[q + 1] - found.Offsets[q], expectedCount);
        ASSERT_EQ(guaranteed.Offsets[q + 1] - guaranteed.Offsets[q], expectedCount + 1);
        for (itk::SizeValueType e = 0; e < expectedCount; ++e)
        {
          EXPECT_EQ(found.Columns[found.Offsets[q] + e], all[e].second) << dimension << "D, k " << k;
          EXPECT_EQ(found.Costs[found.Offsets[q] + e], all[e].first);
          EXPECT_EQ(guaranteed.Columns[guaranteed.Offsets[q] + e], all[e].second);
        }
        // The guarantee edge: a distinct point for every query.
        const auto partner = guaranteed.Columns[guaranteed.Offsets[q + 1] - 1];
        ASSERT_LT(partner, 300u);
        EXPECT_FALSE(partnerUsed[partner]);
        partnerUsed[partner] = true;
      }
    }
  }
  const std::vector<double> one{ 0.0, 0.0 };
  const std::vector<double> nan{ 0.0, std::numeric_limits<double>::quiet_NaN() };
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::NearestCandidates(2, nan, one, 1, false)); },
    "NearestCandidates: coordinates must be finite");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::NearestCandidates(2, one, nan, 1, false)); },
    "NearestCandidates: coordinates must be finite");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::NearestCandidates(5, std::vector<double>(5), std::vector<double>(5), 1, false)); },
    "NearestCandidates: bad dimension, arrays or k");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::NearestCandidates(2, one, {}, 1, false)); },
    "NearestCandidates: bad dimension, arrays or k");
  UnionOfSpheresTest::ExpectThrowNaming<std::invalid_argument>(
    [&] { static_cast<void>(itk::NearestCandidates(2, std::vector<double>(4), one, 1, true)); },
    "NearestCandidates: more queries than points cannot all be assigned");
}
