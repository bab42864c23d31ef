# uos, the command line: one program with a subcommand per job. In an ITK tree or an
# ITKModuleExternal build the module is one of ITK's, found as such with the IO uos reads and writes.
if(COMMAND itk_module_impl)
  find_package(ITK REQUIRED COMPONENTS UnionOfSpheres ${UnionOfSpheres_CLI_ITK_COMPONENTS})
  include(${ITK_USE_FILE})
  include(GNUInstallDirs)
else()
  uos_use_itk(${UnionOfSpheres_CLI_ITK_COMPONENTS})
endif()
# The checks of image files before ITK's readers see them, in a library of the application's own
# that uos and its unit tests link (built for the tests also where uos itself is not).
add_library(uosFileChecks STATIC uosFileChecks.cxx)
target_include_directories(uosFileChecks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uosFileChecks PUBLIC UnionOfSpheres ${ITK_LIBRARIES})
if(NOT COMMAND itk_module_impl)
  # Debian's ITK takes zlib from the system, which ITK_LIBRARIES leaves out.
  find_package(ZLIB REQUIRED)
  target_link_libraries(uosFileChecks PRIVATE ZLIB::ZLIB)
endif()
if(BUILD_TESTING AND NOT COMMAND itk_module_impl)
  add_subdirectory(test)
endif()
if(NOT UnionOfSpheres_BUILD_APPLICATION AND NOT COMMAND itk_module_impl)
  return()
endif()

add_executable(uos
  uos.cxx
  uosCommon.cxx
  uosSpheres.cxx
  uosMatch.cxx
  uosBench.cxx
  uosMorph.cxx
  uosRegister.cxx
  uosSlices.cxx
  uosShapes.cxx
)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(uos PRIVATE uosFileChecks nlohmann_json::nlohmann_json)
target_compile_definitions(uos PRIVATE UnionOfSpheres_VERSION_STRING="${UnionOfSpheres_VERSION}")
# The installed uos finds the installed library beside it, wherever the prefix is.
set_target_properties(uos PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS uos RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The command line's refusals of bad input: a clear message, nothing written.
if(BUILD_TESTING)
  add_test(NAME uos.slices.FactorZeroIsRefused
    COMMAND uos slices ${UnionOfSpheres_SOURCE_DIR}/test/Input/KmeansTest_T1UCharRaw.nii.gz uos-refused.nii.gz --factor 0)
  add_test(NAME uos.slices.TwoDimensionalImageIsRefused
    COMMAND uos slices ${UnionOfSpheres_SOURCE_DIR}/test/Input/FatMRISlice.png uos-refused.nii.gz --factor 2)
  add_test(NAME uos.shapes.SpheresFramesAreUnionsOfSpheres
    COMMAND ${CMAKE_COMMAND} -DUOS=$<TARGET_FILE:uos> -DA=${UnionOfSpheres_SOURCE_DIR}/test/Input/ShapeC.png
      -DB=${UnionOfSpheres_SOURCE_DIR}/test/Input/ShapeCircle.png -DOUT=${CMAKE_CURRENT_BINARY_DIR}/uos-sphere-frames
      -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckSphereFrames.cmake)
  add_test(NAME uos.slices.DicomOutputValidates
    COMMAND ${CMAKE_COMMAND} -DUOS=$<TARGET_FILE:uos> -DIN=${UnionOfSpheres_SOURCE_DIR}/test/Input/CT5N
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/uos-dicom-output -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckDicomOutput.cmake)
  set_tests_properties(uos.slices.DicomOutputValidates PROPERTIES SKIP_REGULAR_EXPRESSION "dciodvfy not found")
  # On a terminal (script gives one) the bar advances pair by pair, with the time left, to 100%.
  add_test(NAME uos.slices.ProgressAdvancesOnATerminal
    COMMAND script -qec "$<TARGET_FILE:uos> slices ${UnionOfSpheres_SOURCE_DIR}/test/Input/KmeansTest_T1UCharRaw.nii.gz ${CMAKE_CURRENT_BINARY_DIR}/uos-progress.nii.gz --factor 2" /dev/null)
  set_tests_properties(uos.slices.ProgressAdvancesOnATerminal PROPERTIES
    PASS_REGULAR_EXPRESSION "slices \\[#+ +\\] +[1-9][0-9]?%  [1-9][0-9]?/61 pairs, [0-9.]+ s elapsed, about [0-9.]+ s left.*100%  61/61 pairs")
  add_test(NAME uos.VersionNamesTheModuleAndITK COMMAND uos --version)
  set_tests_properties(uos.VersionNamesTheModuleAndITK PROPERTIES
    PASS_REGULAR_EXPRESSION "^uos \\(UnionOfSpheres\\) ${UnionOfSpheres_VERSION}, ITK [0-9]+\\.[0-9]+")
  add_test(NAME uos.mirror.ConstantImageIsRefused
    COMMAND uos mirror ${UnionOfSpheres_SOURCE_DIR}/test/Input/Constant32x32.mha)
  set_tests_properties(uos.mirror.ConstantImageIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "uos mirror: the image is constant \\(7.000000\\): every line through it is a symmetry line")
  add_test(NAME uos.register.OutlierFactorBelowOneIsRefused
    COMMAND uos register ${UnionOfSpheres_SOURCE_DIR}/test/Input/RatLungSlice1.mha
      ${UnionOfSpheres_SOURCE_DIR}/test/Input/RatLungSlice2.mha --outlier-factor 0.5)
  set_tests_properties(uos.register.OutlierFactorBelowOneIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "--outlier-factor takes 0 \\(off\\) or a number of at least 1, not 0.5")
  set_tests_properties(uos.slices.FactorZeroIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "--factor takes a whole number from 1 to 64, not 0")
  # Hostile input and outputs: each refused before any work, naming the file or option (and a
  # test that prints OUT-WRITTEN or INPUT-CHANGED fails).
  set(in ${UnionOfSpheres_SOURCE_DIR}/test/Input)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/uos-refusals)
  function(uos_refusal name expected)
    add_test(NAME uos.refusal.${name} COMMAND sh -c "mkdir -p ${scratch} && cd ${scratch} && ${ARGN}")
    set_tests_properties(uos.refusal.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expected}"
      FAIL_REGULAR_EXPRESSION "OUT-WRITTEN|INPUT-CHANGED")
  endfunction()
  uos_refusal(SpheresOverTheirInput "the output .*copy.png is the input"
    "cp ${in}/FatMRISlice.png copy.png && $<TARGET_FILE:uos> spheres copy.png ./copy.png; cmp -s copy.png ${in}/FatMRISlice.png || echo INPUT-CHANGED")
  uos_refusal(MorphFrameOverAnInput "the output b0.png is the input"
    "cp ${in}/ShapeC.png b0.png && $<TARGET_FILE:uos> morph ${in}/ShapeCircle.png b0.png b%d.png --frames 2")
  uos_refusal(SlicesToAFlatFormat "is a 2D format, which would keep one slice"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.png --factor 2")
  uos_refusal(SlicesHugeFactor "--factor takes a whole number from 1 to 64, not 2000"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2000")
  uos_refusal(SlicesTinySpacing "asks for a slice factor of [0-9]+; at most 64"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --spacing 0.0005")
  uos_refusal(MorphNegativeFrames "--frames takes a whole number from 2 to 10000, not -1"
    "$<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png f%d.png --frames -1")
  uos_refusal(ShapesLabelOutOfRange "--label takes a whole number from 0 to 255, not 300"
    "$<TARGET_FILE:uos> shapes ${in}/ShapeC.png ${in}/ShapeCircle.png s%d.png --frames 2 --label 300")
  uos_refusal(SlicesBadWeights "--weights takes four numbers wp,ws,wf,wz, each finite and at least 0, not 'a,b,c,d'"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --weights a,b,c,d")
  # Options the filters refuse are checked before the unions are built, by their CLI names.
  uos_refusal(MatchNanWeight "--weights takes four numbers wp,ws,wf,wz, each finite and at least 0, not 'nan,1,1,1'"
    "$<TARGET_FILE:uos> match ${in}/ShapeC.png ${in}/ShapeCircle.png --weights nan,1,1,1")
  uos_refusal(SpheresSphericityOutOfRange "--sphericity takes a number in \\(0, 1\\], not 0"
    "$<TARGET_FILE:uos> spheres ${in}/ShapeC.png s.vtk --sphericity 0")
  uos_refusal(RegisterTrimOutOfRange "--trim takes a number in \\[0, 0.9\\], not 1"
    "$<TARGET_FILE:uos> register ${in}/ShapeC.png ${in}/ShapeCircle.png --transform rigid --trim 1")
  # Options given twice or empty were taken silently (the last value, or 0); evaluate ignored --factor.
  uos_refusal(RepeatedOption "option --factor is given twice; give it once"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --factor 3")
  uos_refusal(EmptyOptionValue "option --axis needs a value, not an empty one"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --axis ''")
  uos_refusal(EmptyOptionValueAfterEquals "option --axis needs a value, not an empty one"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --axis=")
  uos_refusal(FlagWithAValue "option --json is a flag and takes no value"
    "$<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --json=1")
  uos_refusal(EvaluateTakesNoFactor "the leave-out test sets the slice factor itself \\(--keep K\\)"
    "$<TARGET_FILE:uos> evaluate ${in}/KmeansTest_T1UCharRaw.nii.gz --keep 2 --factor 2")
  # libpng aborted the process on a width of 0 in the PNG header.
  uos_refusal(PngOfWidthZero "z.png is damaged: its PNG header \\(IHDR\\) gives a width of 0 pixels"
    "cp ${in}/FatMRISlice.png z.png && printf '\\000\\000\\000\\000' | dd of=z.png bs=1 seek=16 conv=notrunc 2>/dev/null && $<TARGET_FILE:uos> spheres z.png s.vtk")
  add_test(NAME uos.slices.OptionValueAfterEquals
    COMMAND uos slices ${in}/KmeansTest_T1UCharRaw.nii.gz ${CMAKE_CURRENT_BINARY_DIR}/uos-equals.mha --factor=2 --axis=2)
  set_tests_properties(uos.slices.OptionValueAfterEquals PROPERTIES PASS_REGULAR_EXPRESSION "factor: 2")
  # libpng aborted the process on a PNG cut in its header chunks; ITK's JPEG reader crashed on a
  # JPEG of 20 bytes and read one cut in its image data as if whole.
  uos_refusal(PngCutInItsHeader "cuthead.png is cut short or damaged: its PNG chunk 'PLTE' at byte 33 claims 768 bytes, and 15 remain"
    "head -c 60 ${in}/FatMRISlice.png > cuthead.png && $<TARGET_FILE:uos> spheres cuthead.png s.vtk")
  uos_refusal(JpegCutInItsHeader "cuthead.jpg is cut short or damaged: it ends, or holds no JPEG marker, at byte 20, before the image data"
    "$<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png ja%d.jpg --frames 2 > /dev/null && head -c 20 ja0.jpg > cuthead.jpg && $<TARGET_FILE:uos> register cuthead.jpg ${in}/ShapeC.png --transform rigid")
  uos_refusal(JpegCutInItsImageData "cutdata.jpg is cut short or damaged: its image data end at byte 2000 without the JPEG end-of-image marker"
    "$<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png jb%d.jpg --frames 2 > /dev/null && head -c 2000 jb0.jpg > cutdata.jpg && $<TARGET_FILE:uos> spheres cutdata.jpg s.vtk --binary")
  # ITK's VTK image reader zero-filled a binary file cut short (exit 0).
  uos_refusal(VtkImageCutShort "cutv.vtk is cut short: its header claims 65536 bytes of pixels, the file holds 29619"
    "$<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png vt%d.vtk --frames 2 > /dev/null && head -c 30000 vt0.vtk > cutv.vtk && $<TARGET_FILE:uos> spheres cutv.vtk s.vtk")
  uos_refusal(NiftiPairCutShort "pair0.hdr is cut short: its header claims 65536 bytes of pixels, the file holds 32768"
    "$<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png pair%d.hdr --frames 2 > /dev/null && truncate -s 32768 pair0.img && $<TARGET_FILE:uos> spheres pair0.hdr s.vtk")
  uos_refusal(NiftiCutShort "cut.nii.gz is cut short or damaged"
    "head -c 150000 ${in}/KmeansTest_T1UCharRaw.nii.gz > cut.nii.gz && $<TARGET_FILE:uos> slices cut.nii.gz out.mha --factor 2")
  uos_refusal(MetaImageCutShort "cut.mha is cut short: its header claims 3989783 bytes of compressed pixels"
    "head -c 300000 ${in}/CraniumCTInferior.mha > cut.mha && $<TARGET_FILE:uos> slices cut.mha out.mha --factor 2")
  uos_refusal(FourDimensionalImage "4d.mha has 4 dimensions \\(2 along axis 3\\)"
    "printf 'NDims = 4\\nDimSize = 4 4 4 2\\nElementType = MET_UCHAR\\nElementDataFile = LOCAL\\n' > 4d.mha && head -c 128 /dev/zero >> 4d.mha && $<TARGET_FILE:uos> slices 4d.mha out.mha --factor 2")
  uos_refusal(SkewedDirection "skew.mha has a direction matrix that is not orthonormal"
    "printf 'NDims = 3\\nDimSize = 4 4 4\\nTransformMatrix = 1 0 0 0 2 0 0 0 1\\nElementType = MET_UCHAR\\nElementDataFile = LOCAL\\n' > skew.mha && head -c 64 /dev/zero >> skew.mha && $<TARGET_FILE:uos> morph skew.mha skew.mha f%d.png --frames 2")
  uos_refusal(SlicesSagittalInAMissingDirectory "cannot write the output nodir/x.png: the directory .*nodir does not exist"
    "rm -f out.mha && $<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --sagittal nodir/x.png; test -e out.mha && echo OUT-WRITTEN")
  # Root may write anywhere by the permission bits, but no file can be made in /proc: checked by
  # making one, before any output is written.
  uos_refusal(SlicesSagittalWhereNoFileCanBeMade "cannot write the output /proc/x.png: no file can be made in /proc"
    "rm -f out.mha && $<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --sagittal /proc/x.png; test -e out.mha && echo OUT-WRITTEN")
  uos_refusal(MontageWhereNoFileCanBeMade "cannot write the output /proc/m.png: no file can be made in /proc"
    "rm -f pf0.png && $<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png pf%d.png --frames 2 --montage /proc/m.png; test -e pf0.png && echo OUT-WRITTEN")
  uos_refusal(SpheresFractionalLabel "--label takes a whole number, not 2.7"
    "$<TARGET_FILE:uos> spheres ${in}/ShapeC.png s.vtk --binary --label 2.7")
  # An output that no writer takes, or that is a directory, failed after the work (and after the
  # other outputs were written).
  uos_refusal(SlicesSagittalUnknownExtension "cannot write the output sag.xyz: no ITK image writer takes the extension '.xyz'"
    "rm -f out.mha && $<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz out.mha --factor 2 --sagittal sag.xyz; test -e out.mha && echo OUT-WRITTEN")
  uos_refusal(MorphMontageIsADirectory "the output mdir is a directory; give a file name"
    "rm -f md0.png && mkdir -p mdir && $<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png md%d.png --frames 2 --montage mdir; test -e md0.png && echo OUT-WRITTEN")
  uos_refusal(RegisterTransformUnknownExtension "cannot write the output t.xyz: no ITK transform writer takes its extension"
    "rm -f r.png && $<TARGET_FILE:uos> register ${in}/ShapeC.png ${in}/ShapeCircle.png --transform rigid --binary --out t.xyz --resampled r.png; test -e r.png && echo OUT-WRITTEN")
  uos_refusal(SlicesOverAFile "existing exists and is a file; a DICOM series needs a new directory"
    "touch existing && $<TARGET_FILE:uos> slices ${in}/KmeansTest_T1UCharRaw.nii.gz existing --factor 2")
  uos_refusal(SpheresLabelNotInTheImage "ShapeC.png has no pixel of --label 7: the object is empty"
    "$<TARGET_FILE:uos> spheres ${in}/ShapeC.png s.vtk --binary --label 7")
  uos_refusal(SlicesDamagedDicom "the DICOM file cut/2392 is damaged"
    "rm -rf cut && mkdir cut && cp ${in}/CT5N/* cut/ && truncate -s 1968 cut/2392 && $<TARGET_FILE:uos> slices cut out.mha --factor 2")
  uos_refusal(NrrdNanSpacing "nan.nrrd has a geometry that is not finite \\('spacings: nan nan'\\)"
    "printf 'NRRD0004\\ntype: uchar\\ndimension: 2\\nsizes: 4 4\\nspacings: nan nan\\nencoding: raw\\n\\n' > nan.nrrd && head -c 16 /dev/zero >> nan.nrrd && $<TARGET_FILE:uos> spheres nan.nrrd s.vtk")
  uos_refusal(MetaImageNanSpacing "nanspacing.mha has a geometry that is not finite \\('ElementSpacing = nan 1'\\)"
    "printf 'NDims = 2\\nDimSize = 4 4\\nElementSpacing = nan 1\\nElementType = MET_UCHAR\\nElementDataFile = LOCAL\\n' > nanspacing.mha && head -c 16 /dev/zero >> nanspacing.mha && $<TARGET_FILE:uos> spheres nanspacing.mha s.vtk")
  uos_refusal(MetaImageHeaderThatDoesNotParse "cannot read notype.mha: MetaImageIO cannot parse its header"
    "printf 'NDims = 2\\nDimSize = 4 4\\nElementDataFile = LOCAL\\n' > notype.mha && head -c 16 /dev/zero >> notype.mha && $<TARGET_FILE:uos> spheres notype.mha s.vtk")
  # ITK's OFF and VTK mesh readers trust the header's counts: 34 bytes claiming 10^9 points looped
  # for minutes or took gigabytes.
  uos_refusal(OffMeshClaimingTooManyPoints "big.off is damaged or cut short: its header claims 1000000000 points and 1 cells, which need at least 6000000002 bytes; the file holds 34"
    "printf 'OFF\\n1000000000 1 0\\n0 0 0\\n3 0 1 2\\n\\n' > big.off && $<TARGET_FILE:uos> spheres big.off s.vtk")
  uos_refusal(VtkMeshClaimingTooManyIndices "big.vtk is damaged or cut short: its header claims 3 points and 4000000000 cell indices"
    "printf '# vtk DataFile Version 3.0\\nx\\nASCII\\nDATASET POLYDATA\\nPOINTS 3 float\\n0 0 0 1 0 0 0 1 0\\nPOLYGONS 1000000000 4000000000\\n3 0 1 2\\n' > big.vtk && $<TARGET_FILE:uos> shapes big.vtk ${in}/ShapeSphere.off sh%d.mha --frames 2")
  uos_refusal(EvaluateNanVoxel "nanvoxel.mha has a voxel that is not finite \\(nan\\) at \\[0, 0, 1\\]"
    "printf 'NDims = 3\\nDimSize = 4 4 3\\nElementType = MET_FLOAT\\nElementDataFile = LOCAL\\n' > nanvoxel.mha && head -c 64 /dev/zero >> nanvoxel.mha && printf '\\000\\000\\300\\177' >> nanvoxel.mha && head -c 124 /dev/zero >> nanvoxel.mha && $<TARGET_FILE:uos> evaluate nanvoxel.mha --keep 2")
  # Label mode cast a NaN voxel to some label and wrote the result (exit 0).
  uos_refusal(SlicesLabelsNanVoxel "nanlabels.mha has a voxel that is not finite \\(nan\\) at \\[0, 0, 1\\]"
    "rm -f out.mha && printf 'NDims = 3\\nDimSize = 4 4 3\\nElementType = MET_FLOAT\\nElementDataFile = LOCAL\\n' > nanlabels.mha && head -c 64 /dev/zero >> nanlabels.mha && printf '\\000\\000\\300\\177' >> nanlabels.mha && head -c 124 /dev/zero >> nanlabels.mha && $<TARGET_FILE:uos> slices nanlabels.mha out.mha --factor 2 --labels; test -e out.mha && echo OUT-WRITTEN")
  # The registration's binned copy named a pixel of half the index, and no file.
  uos_refusal(RegisterNanPixel "nangrey.nrrd has a pixel that is not finite \\(nan\\) at \\[2, 1\\]"
    "printf 'NRRD0004\\ntype: float\\ndimension: 2\\nsizes: 4 4\\nencoding: raw\\nendian: little\\n\\n' > nangrey.nrrd && head -c 24 /dev/zero >> nangrey.nrrd && printf '\\000\\000\\300\\177' >> nangrey.nrrd && head -c 36 /dev/zero >> nangrey.nrrd && $<TARGET_FILE:uos> register ${in}/FatMRISlice.png nangrey.nrrd --transform rigid")
  uos_refusal(BinaryNanPixel "nanlabel.nrrd has a pixel that is not finite \\(nan\\) at \\[0, 0\\]"
    "printf 'NRRD0004\\ntype: float\\ndimension: 2\\nsizes: 2 2\\nencoding: raw\\nendian: little\\n\\n\\000\\000\\300\\177' > nanlabel.nrrd && head -c 12 /dev/zero >> nanlabel.nrrd && $<TARGET_FILE:uos> spheres nanlabel.nrrd s.vtk --binary")
  uos_refusal(MorphFramesRequired "--frames is required: give it a whole number from 2 to 10000"
    "$<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png f%d.png")
  uos_refusal(MorphDifferentGrids "FatMRISlice.png \\(256 x 256 pixels.*lie on different grids .*give --resample"
    "$<TARGET_FILE:uos> morph ${in}/BrainProtonDensitySliceBorder20.png ${in}/FatMRISlice.png f%d.png --frames 2")
  uos_refusal(SpheresNegativeHeightScale "--height-scale takes a number of at least 0, not -1"
    "$<TARGET_FILE:uos> spheres ${in}/FatMRISlice.png s.vtk --height-scale -1")
  uos_refusal(SlicesOverMaximumMemory "the output of 256 x 256 x 3393 voxels needs about 2.78 GB, more than --max-memory 0.5 GB"
    "rm -f big.mha && $<TARGET_FILE:uos> slices ${in}/CraniumCTInferior.mha big.mha --factor 64 --max-memory 0.5; test -e big.mha && echo OUT-WRITTEN")
  # 100000 x 100000 pixels in a few compressed bytes: ITK said "Failed to allocate memory for
  # image." after trying, and would have taken 50 GB where the machine had them.
  uos_refusal(InputOverMaximumMemory "reading bomb.mha \\(100000 x 100000 pixels\\) needs about 50 GB, more than --max-memory 8 GB"
    "printf 'NDims = 2\\nDimSize = 100000 100000\\nElementType = MET_UCHAR\\nCompressedData = True\\nCompressedDataSize = 4\\nElementDataFile = LOCAL\\nabcd' > bomb.mha && $<TARGET_FILE:uos> spheres bomb.mha s.vtk --max-memory 8")
  uos_refusal(MontageOverMaximumMemory "the montage of 10000 frames of 256 x 256 pixels needs about 3.28 GB"
    "rm -f mf0.png && $<TARGET_FILE:uos> morph ${in}/ShapeC.png ${in}/ShapeCircle.png mf%d.png --frames 10000 --montage m.png --max-memory 1; test -e mf0.png && echo OUT-WRITTEN")
  uos_refusal(MeshGridOverMaximumMemory "the grid of 2.2e\\+16 voxels at --spacing 0.0001 needs about"
    "$<TARGET_FILE:uos> shapes ${in}/ShapeBox.off ${in}/ShapeSphere.off sh%d.mha --frames 3 --spacing 0.0001")
  uos_refusal(BenchWithoutData "give --data DIR, the folder of the module's test images"
    "$<TARGET_FILE:uos> bench register")
  uos_refusal(MaximumMemoryNotANumber "--max-memory takes a number, not 'abc'"
    "$<TARGET_FILE:uos> spheres ${in}/FatMRISlice.png s.vtk --max-memory abc")
  # A real head CT's bone is nearly symmetric about its left-right mid-plane.
  add_test(NAME uos.mirror.HeadVolumeHasALeftRightSymmetryPlane
    COMMAND uos mirror ${UnionOfSpheres_SOURCE_DIR}/test/Input/CraniumCTInferior.mha --threshold 300 --json)
  set_tests_properties(uos.mirror.HeadVolumeHasALeftRightSymmetryPlane PROPERTIES
    PASS_REGULAR_EXPRESSION "\"symmetry_normal\": \\[0\\.99[0-9]*, -?0\\.[01][0-9]*, -?0\\.[01][0-9]*\\]")
  uos_refusal(MirrorVolumeWithoutTheObject "CraniumCTInferior.mha has no pixel above --threshold 90000: the object is empty"
    "$<TARGET_FILE:uos> mirror ${in}/CraniumCTInferior.mha --threshold 90000")
  uos_refusal(MirrorSplitOfOneObject "SplitObjects needs two separate objects; the object of ForegroundValue 1 has 1 connected part"
    "printf 'NDims = 3\\nDimSize = 4 4 4\\nElementType = MET_UCHAR\\nElementDataFile = LOCAL\\n' > one.mha && head -c 21 /dev/zero >> one.mha && printf '\\001' >> one.mha && head -c 42 /dev/zero >> one.mha && $<TARGET_FILE:uos> mirror one.mha --split")
  uos_refusal(MirrorGreyVolumeWithoutThreshold "CraniumCTInferior.mha has negative or fractional values, as a grey volume does: give --threshold T"
    "$<TARGET_FILE:uos> mirror ${in}/CraniumCTInferior.mha")
  # --binary and --no-surface-refine, which uos mirror documents, are taken: a block centred at
  # x = 3.5 is symmetric about that plane.
  add_test(NAME uos.mirror.BinaryBlockIsSymmetricAboutItsMiddle COMMAND sh -c "mkdir -p ${scratch} && cd ${scratch} && printf 'NDims = 3\\nDimSize = 8 8 8\\nElementType = MET_UCHAR\\nElementDataFile = LOCAL\\n' > block.mha && for z in 0 1 2 3 4 5 6 7; do for y in 0 1 2 3 4 5 6 7; do if [ $z -ge 2 ] && [ $z -le 5 ] && [ $y -ge 2 ] && [ $y -le 5 ]; then printf '\\000\\001\\001\\001\\001\\001\\001\\000'; else head -c 8 /dev/zero; fi; done; done >> block.mha && $<TARGET_FILE:uos> mirror block.mha --binary --no-surface-refine --json")
  set_tests_properties(uos.mirror.BinaryBlockIsSymmetricAboutItsMiddle PROPERTIES
    PASS_REGULAR_EXPRESSION "\"symmetry_normal\": \\[1, 0, 0\\], \"symmetry_point\": \\[3\\.5, ")
  uos_refusal(MirrorAxisOutOfRange "--axis takes x or y"
    "$<TARGET_FILE:uos> mirror ${in}/FatMRISlice.png --axis z")
  # Float labels are objects as they are: 0.5 is not cast to 0.
  add_test(NAME uos.spheres.BinaryFloatLabelsKeepTheirValue COMMAND sh -c "mkdir -p ${scratch} && cd ${scratch} && printf 'NRRD0004\\ntype: float\\ndimension: 2\\nsizes: 2 2\\nencoding: raw\\nendian: little\\n\\n' > half.nrrd && for i in 1 2 3 4; do printf '\\000\\000\\000\\077' >> half.nrrd; done && $<TARGET_FILE:uos> spheres half.nrrd s.vtk --binary --json")
  set_tests_properties(uos.spheres.BinaryFloatLabelsKeepTheirValue PROPERTIES
    PASS_REGULAR_EXPRESSION "\"coverage\": 1")
  set_tests_properties(uos.slices.TwoDimensionalImageIsRefused PROPERTIES
    PASS_REGULAR_EXPRESSION "is a 2D image \\(one slice\\); slice interpolation needs a volume")
endif()
