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
#ifndef itkUnionOfSpheresTestHelpers_h
#define itkUnionOfSpheresTestHelpers_h

#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"
#include <cmath>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

/** What the module's GoogleTest files share: the test inputs, pi, and the checks every class gets. */
namespace UnionOfSpheresTest
{
constexpr double Pi = 3.14159265358979323846;

/** An image direction that turns the first two axes by `angle` radians and keeps the others. */
template <typename TImage>
typename TImage::DirectionType
TurnedDirection(double angle)
{
  typename TImage::DirectionType direction;
  direction.SetIdentity();
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  return direction;
}

/** Asserts that `actual` holds the pixels of `expected` over the latter's region; `context` names
 * the case in the message. */
template <typename TImage>
void
ExpectSamePixels(const TImage * expected, const TImage * actual, const std::string & context)
{
  itk::ImageRegionConstIterator<TImage> in(expected, expected->GetLargestPossibleRegion());
  for (itk::ImageRegionConstIterator<TImage> it(actual, expected->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it, ++in)
  {
    ASSERT_EQ(it.Get(), in.Get()) << context << " at " << it.GetIndex();
  }
}

/** An image of test/Input. */
template <typename TImage>
typename TImage::Pointer
ReadInput(const std::string & name)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(std::string(UnionOfSpheres_TEST_INPUT) + "/" + name);
  reader->Update();
  return reader->GetOutput();
}

/** ITK's basic object checks (as ITK_EXERCISE_BASIC_OBJECT_METHODS): the class and superclass names,
 * and a PrintSelf that names each of `parameters`. */
template <typename TObject>
void
ExpectBasicObjectMethods(TObject * object, const char * className, const char * superclassName,
                         std::initializer_list<const char *> parameters = {})
{
  EXPECT_STREQ(object->GetNameOfClass(), className);
  EXPECT_STREQ(object->TObject::Superclass::GetNameOfClass(), superclassName);
  std::ostringstream printed;
  object->Print(printed);
  for (const char * parameter : parameters)
  {
    EXPECT_NE(printed.str().find(parameter), std::string::npos) << className << " does not print " << parameter;
  }
}
/** Expects `statement()` to throw a TException (an itk::ExceptionObject or another std::exception)
 * whose message holds `text`, so that a test of a refusal also checks that it names the problem. */
template <typename TException = std::exception, typename TStatement>
void
ExpectThrowNaming(const TStatement & statement, const std::string & text, const char * file = __builtin_FILE(),
                  int line = __builtin_LINE())
{
  try
  {
    statement();
    ADD_FAILURE_AT(file, line) << "nothing was thrown; expected a message with '" << text << "'";
  }
  catch (const TException & e)
  {
    if (std::string(e.what()).find(text) == std::string::npos)
    {
      ADD_FAILURE_AT(file, line) << "the message does not name '" << text << "'; the message: " << e.what();
    }
  }
}
} // namespace UnionOfSpheresTest

#endif
