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
// Simplification by clustering: containment, sphericity, counts, targets, determinism, bad input.

#include "itkBinaryImageToUnionOfSpheresFilter.h"
#include "itkCommand.h"
#include "itkImageFileReader.h"
#include "itkImageToUnionOfSpheresFilter.h"
#include "itkUnionOfSpheresSimplifyFilter.h"
#include "itkUnionOfSpheresTestHelpers.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace
{
using ImageType = itk::Image<float, 2>;
using SpheresType = itk::UnionOfSpheres<double, 3>;
using SimplifierType = itk::UnionOfSpheresSimplifyFilter<SpheresType>;

/** The union of a real image from test/Input, built once per image. */
const SpheresType *
RealSpheres(const std::string & name)
{
  static std::map<std::string, SpheresType::Pointer> cache;
  auto &                                             spheres = cache[name];
  if (!spheres)
  {
    auto reader = itk::ImageFileReader<ImageType>::New();
    reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/" + name);
    auto builder = itk::ImageToUnionOfSpheresFilter<ImageType, SpheresType>::New();
    builder->SetInput(reader->GetOutput());
    builder->Update();
    spheres = builder->GetOutput();
    spheres->DisconnectPipeline();
  }
  return spheres;
}

SpheresType::Pointer
Simplify(const SpheresType * input, double sphericity, itk::SizeValueType target = 0)
{
  auto simplifier = SimplifierType::New();
  simplifier->SetInput(input);
  simplifier->SetSphericity(sphericity);
  simplifier->SetTargetNumberOfSpheres(target);
  simplifier->Update();
  SpheresType::Pointer out = simplifier->GetOutput();
  out->DisconnectPipeline();
  return out;
}

/** Every input sphere lies in the sphere of its cluster, every input sphere is in exactly one
 * cluster, and each cluster's sphericity is >= the threshold. */
void
ExpectValidClusters(const SpheresType * input, const SpheresType * output, double sphericity)
{
  const auto & members = output->GetProvenance();
  ASSERT_EQ(members.GetNumberOfLists(), output->GetNumberOfSpheres());
  std::vector<int> seen(input->GetNumberOfSpheres(), 0);
  for (itk::SizeValueType c = 0; c < output->GetNumberOfSpheres(); ++c)
  {
    const double radius = output->GetRadius(c);
    double       largest = 0.0;
    for (const auto s : members[c])
    {
      ++seen[s];
      largest = std::max(largest, input->GetRadius(s));
      const double reach = input->GetCenter(s).EuclideanDistanceTo(output->GetCenter(c)) + input->GetRadius(s);
      ASSERT_LE(reach, radius * (1.0 + 1e-12)) << "input sphere " << s << " sticks out of cluster " << c;
    }
    ASSERT_GE(largest / radius, sphericity * (1.0 - 1e-12)) << "cluster " << c;
    ASSERT_EQ(input->GetRadius(*members[c].begin()), largest) << "the seed is the largest member";
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()));
}
} // namespace

TEST(UnionOfSpheresPipeline, AnUpToDateSourceRunsOnce)
{
  // PointSet leaves its buffered region unset; the union records it, or every filter downstream
  // would build the union again.
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/RatLungSlice1.mha");
  auto         builder = itk::ImageToUnionOfSpheresFilter<ImageType, SpheresType>::New();
  unsigned int runs = 0;
  auto         count = itk::CStyleCommand::New();
  count->SetClientData(&runs);
  count->SetCallback(
    [](itk::Object *, const itk::EventObject &, void * data) { ++*static_cast<unsigned int *>(data); });
  builder->AddObserver(itk::StartEvent(), count);
  builder->SetInput(reader->GetOutput());
  builder->Update();
  auto simplifier = SimplifierType::New();
  simplifier->SetInput(builder->GetOutput());
  simplifier->Update();
  simplifier->SetSphericity(0.5);
  simplifier->Update();
  EXPECT_EQ(runs, 1u);
  builder->SetHeightScale(8);
  simplifier->Update();
  EXPECT_EQ(runs, 2u); // a changed parameter still runs it again
}

TEST(UnionOfSpheresSimplify, RealBrainSliceClustersAreValid)
{
  const auto * input = RealSpheres("BrainProtonDensitySliceBorder20.png");
  const auto   output = Simplify(input, 0.65);
  ExpectValidClusters(input, output, 0.65);
  EXPECT_LE(output->GetNumberOfSpheres(), 0.15 * input->GetNumberOfSpheres());
  // Neighbours overlap and are listed largest first.
  const auto & neighbors = output->GetNeighbors();
  for (itk::SizeValueType c = 0; c < output->GetNumberOfSpheres(); c += 37)
  {
    double previous = std::numeric_limits<double>::infinity();
    for (const auto n : neighbors[c])
    {
      EXPECT_LT(output->GetCenter(c).EuclideanDistanceTo(output->GetCenter(n)),
                output->GetRadius(c) + output->GetRadius(n));
      EXPECT_LE(output->GetRadius(n), previous);
      previous = output->GetRadius(n);
    }
  }
}

TEST(UnionOfSpheresSimplify, CountFallsWithTheThreshold)
{
  const auto *       input = RealSpheres("RatLungSlice1.mha");
  itk::SizeValueType previous = input->GetNumberOfSpheres() + 1;
  for (const double sphericity : { 1.0, 0.9, 0.8, 0.65, 0.5, 0.3 })
  {
    const auto output = Simplify(input, sphericity);
    ExpectValidClusters(input, output, sphericity);
    EXPECT_LT(output->GetNumberOfSpheres(), previous) << "sphericity " << sphericity;
    previous = output->GetNumberOfSpheres();
  }
}

TEST(UnionOfSpheresSimplify, TargetCountsAreMet)
{
  const auto * input = RealSpheres("RatLungSlice1.mha");
  for (const itk::SizeValueType target : { 500u, 2000u })
  {
    const auto output = Simplify(input, 0.65, target);
    EXPECT_NEAR(static_cast<double>(output->GetNumberOfSpheres()), target, 0.05 * target);
  }
}

TEST(UnionOfSpheresSimplify, BinaryShapeClustersAreValid)
{
  using LabelImage = itk::Image<unsigned char, 2>;
  using CirclesType = itk::UnionOfSpheres<double, 2>;
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/ShapeC.png");
  auto builder = itk::BinaryImageToUnionOfSpheresFilter<LabelImage>::New();
  builder->SetInput(reader->GetOutput());
  builder->SetForegroundValue(255);
  auto simplifier = itk::UnionOfSpheresSimplifyFilter<CirclesType>::New();
  simplifier->SetInput(builder->GetOutput());
  simplifier->Update();
  const auto * input = builder->GetOutput();
  const auto * output = simplifier->GetOutput();
  ASSERT_GT(output->GetNumberOfSpheres(), 0u);
  EXPECT_LT(output->GetNumberOfSpheres(), input->GetNumberOfSpheres());
  for (itk::SizeValueType c = 0; c < output->GetNumberOfSpheres(); ++c)
  {
    for (const auto s : output->GetProvenance()[c])
    {
      ASSERT_LE(input->GetCenter(s).EuclideanDistanceTo(output->GetCenter(c)) + input->GetRadius(s),
                output->GetRadius(c) * (1.0 + 1e-12));
    }
  }
}

TEST(UnionOfSpheresSimplify, DeterministicForAnyThreadCount)
{
  const auto * input = RealSpheres("RatLungSlice1.mha");
  const auto   before = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
  const auto a = Simplify(input, 0.65);
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(std::max(2u, before));
  const auto b = Simplify(input, 0.65);
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(before);
  ASSERT_EQ(a->GetNumberOfSpheres(), b->GetNumberOfSpheres());
  for (itk::SizeValueType c = 0; c < a->GetNumberOfSpheres(); ++c)
  {
    ASSERT_EQ(a->GetCenter(c), b->GetCenter(c));
    ASSERT_EQ(a->GetRadius(c), b->GetRadius(c));
  }
  EXPECT_EQ(a->GetProvenance().Items, b->GetProvenance().Items);
}

TEST(UnionOfSpheresSimplify, IdenticalSpheresCollapseIntoOne)
{
  auto input = SpheresType::New();
  for (int i = 0; i < 5; ++i)
  {
    SpheresType::PointType c;
    c.Fill(1.0);
    input->AddSphere(c, 2.0);
  }
  const auto output = Simplify(input, 1.0);
  ASSERT_EQ(output->GetNumberOfSpheres(), 1u);
  EXPECT_NEAR(output->GetRadius(0), 2.0, 1e-9);
  EXPECT_EQ(output->GetProvenance()[0].size(), 5u);
}

TEST(UnionOfSpheresSimplify, BadInput)
{
  const auto empty = Simplify(SpheresType::New(), 0.65);
  EXPECT_EQ(empty->GetNumberOfSpheres(), 0u) << "an empty union simplifies to an empty union";
  const auto * input = RealSpheres("RatLungSlice1.mha");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(Simplify(input, 0.0)); },
                                                              "Sphericity 0 is outside");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(Simplify(input, 1.5)); },
                                                              "Sphericity 1.5 is outside");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(Simplify(input, -0.2)); },
                                                              "Sphericity -0.2 is outside");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(Simplify(input, std::numeric_limits<double>::quiet_NaN())); }, "Sphericity nan is outside");
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>(
    [&] { static_cast<void>(Simplify(input, 0.65, input->GetNumberOfSpheres() + 1)); }, "exceeds the");
  // A target of 0 is documented as "no target": the Sphericity threshold decides.
  EXPECT_EQ(Simplify(input, 0.8, 0)->GetNumberOfSpheres(), Simplify(input, 0.8)->GetNumberOfSpheres());
  EXPECT_NE(Simplify(input, 0.8, 0)->GetNumberOfSpheres(), Simplify(input, 0.5)->GetNumberOfSpheres());
  auto                   bad = SpheresType::New();
  SpheresType::PointType c;
  c.Fill(std::numeric_limits<double>::quiet_NaN());
  bad->AddSphere(c, 1.0);
  UnionOfSpheresTest::ExpectThrowNaming<itk::ExceptionObject>([&] { static_cast<void>(Simplify(bad, 0.65)); },
                                                              "sphere 0 has a non-finite centre");
}

TEST(UnionOfSpheresSimplify, BasicObjectMethods)
{
  UnionOfSpheresTest::ExpectBasicObjectMethods(SimplifierType::New().GetPointer(),
                                               "UnionOfSpheresSimplifyFilter",
                                               "MeshSource",
                                               { "Sphericity", "TargetNumberOfSpheres", "MaximumNumberOfSearchSteps" });
}
