#-- # Grading Level Criteria Report
#-- EVALUATION DATE: 2026-12-20
#-- EVALUATORS: [the module's developers]
#--
#-- ## Compliance level 5 star (AKA ITK main modules, or remote modules that could become core modules)
#--   - [ ] Widespread community dependance
#--   - [ ] Above 90% code coverage
#--   - [ ] CI dashboards and testing monitored rigorously
#--   - [X] Key API features are exposed in wrapping interface
#--   - [ ] All requirements of Levels 4,3,2,1
#--
#-- ## Compliance Level 4 star (Very high-quality code, perhaps small community dependance)
#--   - [X] Meets all ITK code style standards
#--   - [ ] No external requirements beyond those needed by ITK proper
#--   - [ ] Builds and passes tests on all supported platforms within 1 month of each core tagged release
#--            - [ ] Windows Shared Library Build with Visual Studio
#--            - [ ] Mac with clang compiller
#--            - [X] Linux with gcc compiler
#--   - [ ] Active developer community dedicated to maintaining code-base
#--   - [ ] 75% code coverage demonstrated for testing suite
#--   - [X] Continuous integration testing performed
#--   - [ ] All requirements of Levels 3,2,1
#--
#-- ## Compliance Level 3 star (Quality beta code)
#--   - [ ] API | executable interface is considered mostly stable and feature complete
#--   - [ ] 10% C0-code coverage demonstrated for testing suite
#--   - [X] Some tests exist and pass on at least some platform
#--   - [ ] All requirements of Levels 2,1
#--
#-- ## Compliance Level 2 star (Alpha code feature API development or niche community/execution environment dependance )
#--   - [X] Compiles for at least 1 niche set of execution envirionments, and perhaps others
#--         (may depend on specific external tools like a java environment, or specific external libraries to work )
#--   - [X] All requirements of Levels 1
#--
#-- ## Compliance Level 1 star (Pre-alpha features under development and code of unknown quality)
#--   - [X] Code complies on at least 1 platform
#--
#-- ## Compliance Level 0 star ( Code/Feature of known poor-quality or deprecated status )
#--   - [ ] Code reviewed and explicitly identified as not recommended for use
#--
#-- ### Please document here any justification for the criteria above
#       External requirement: CGAL (header-only, GPL-3.0-or-later), which makes a linked binary GPL.
#       Tested on Debian 12 (GCC 12, ITK 5.2.1) in CI, and configured and compiled inside ITK 5.4.4
#       without a warning by tools/check-itk-tree.sh. Code coverage has not been measured. The
#       wrapping files are checked by compiling every instantiation they name, not by a wrapping
#       build (Debian's ITK has none).

# This file goes to ITK's Modules/Remote/. GIT_REPOSITORY is where ITK's remote modules are kept,
# for when the module is published there; GIT_TAG pins a commit, as ITK asks of every remote module
# (moved on when ITK takes a new version of the module). tools/check-itk-tree.sh checks this file
# with a clone of this repository and its HEAD in their place.
itk_fetch_module(
  UnionOfSpheres
  "Unions of spheres from images and shapes: slice interpolation and morphing, registration (rigid
to affine, mirror symmetry in 2D and 3D) and shape interpolation, after Tam & Fournier and Ranjan &
Fournier. Needs CGAL."
  MODULE_COMPLIANCE_LEVEL 2
  GIT_REPOSITORY https://github.com/InsightSoftwareConsortium/ITKUnionOfSpheres.git
  GIT_TAG b9dfb7ff7f77025b14db2221d2446c7fa0ae55a4
  )
