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
#ifndef itkUnionOfSpheresTransformTraits_h
#define itkUnionOfSpheresTransformTraits_h

#include "itkAffineTransform.h"
#include "itkCenteredAffineTransform.h"
#include "itkCenteredRigid2DTransform.h"
#include "itkCenteredSimilarity2DTransform.h"
#include "itkEuler2DTransform.h"
#include "itkEuler3DTransform.h"
#include "itkQuaternionRigidTransform.h"
#include "itkRigid2DTransform.h"
#include "itkRigid3DTransform.h"
#include "itkSimilarity2DTransform.h"
#include "itkSimilarity3DTransform.h"
#include "itkUnionOfSpheresRegistration.h"
#include "itkVersorRigid3DTransform.h"
#include <type_traits>

namespace itk
{

/** \class UnionOfSpheresTransformTraits
 * \brief The fit an ITK transform type stands for in the sphere registration: rigid, similarity or
 * affine. Only the transforms specialised here are supported (IsSupported true); the registration
 * methods refuse any other type at compile time, since a fit of the wrong kind would not fit in it.
 *
 * - Rigid: Euler2DTransform, Rigid2DTransform, CenteredRigid2DTransform, Euler3DTransform,
 *   Rigid3DTransform, VersorRigid3DTransform, QuaternionRigidTransform.
 * - Similarity: Similarity2DTransform, CenteredSimilarity2DTransform, Similarity3DTransform.
 * - Affine: AffineTransform, CenteredAffineTransform.
 *
 * \ingroup UnionOfSpheres
 */
template <typename TTransform>
struct UnionOfSpheresTransformTraits
{
  /** Whether the registration can return this transform type. */
  static constexpr bool IsSupported = false;
};

/** The traits of a supported transform of kind `TKind`. */
template <UnionOfSpheresTransformKind TKind>
struct UnionOfSpheresSupportedTransform
{
  /** Whether the registration can return this transform type. */
  static constexpr bool IsSupported = true;
  /** The fit the transform stands for. */
  static constexpr UnionOfSpheresTransformKind Kind = TKind;
};

/** Rigid transforms. */
/**@{*/
template <typename T>
struct UnionOfSpheresTransformTraits<Euler2DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Rigid>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<Rigid2DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Rigid>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<CenteredRigid2DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Rigid>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<Euler3DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Rigid>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<Rigid3DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Rigid>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<VersorRigid3DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Rigid>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<QuaternionRigidTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Rigid>
{};
/**@}*/

/** Similarity transforms. */
/**@{*/
template <typename T>
struct UnionOfSpheresTransformTraits<Similarity2DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Similarity>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<CenteredSimilarity2DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Similarity>
{};
template <typename T>
struct UnionOfSpheresTransformTraits<Similarity3DTransform<T>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Similarity>
{};
/**@}*/

/** Affine transforms. */
/**@{*/
template <typename T, unsigned int VDimension>
struct UnionOfSpheresTransformTraits<AffineTransform<T, VDimension>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Affine>
{};
template <typename T, unsigned int VDimension>
struct UnionOfSpheresTransformTraits<CenteredAffineTransform<T, VDimension>>
  : UnionOfSpheresSupportedTransform<UnionOfSpheresTransformKind::Affine>
{};
/**@}*/

} // end namespace itk

#endif
