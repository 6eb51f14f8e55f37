# Debian packages through CPack's DEB generator, one package per install component:
#   libfabcore0 libfabcore-dev fabcore-tools   libbiofab0 libbiofab-dev biofab-tools
#   libdevfab0 libdevfab-dev devfab-tools
# `cpack -G DEB` in a build folder writes them; a lab installs only the half it needs.
# They are meant to be lintian-clean: each carries usr/share/doc/<package>/copyright and
# changelog.gz (FabCommon.cmake installs them), the commands their manual pages, the
# libraries an ldconfig trigger and no RPATH.
include_guard(GLOBAL)

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "fabtoolkit")
set(CPACK_PACKAGE_VENDOR "fabtoolkit developers")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "fabtoolkit developers <fabtoolkit-dev@users.noreply.github.com>")
# All packages come from one source; the version has no Debian revision (a native package,
# whose changelog is cmake/debian/changelog).
set(CPACK_DEBIAN_PACKAGE_SOURCE "fabtoolkit")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_RESOURCE_FILE_LICENSE "${CMAKE_CURRENT_LIST_DIR}/../LICENSE")
set(CPACK_PACKAGE_DIRECTORY "${CMAKE_BINARY_DIR}/packages")
# Shared libraries need ldconfig after install and removal: a trigger, as Debian wants. CPack
# also writes postinst and postrm scripts that call ldconfig; the post-build script drops them.
set(fab_ldconfig_dir "${CMAKE_BINARY_DIR}/cpack-triggers")
file(WRITE "${fab_ldconfig_dir}/triggers" "activate-noawait ldconfig\n")
set(CPACK_POST_BUILD_SCRIPTS "${CMAKE_CURRENT_LIST_DIR}/debian/drop-ldconfig-scripts.cmake")

set(fab_dev_depends_fabcore "libeigen3-dev, libsuitesparse-dev")
set(fab_dev_depends_biofab "libfabcore-dev")
set(fab_dev_depends_devfab "libfabcore-dev")

# Descriptions: a synopsis under 80 characters that starts with neither the package name nor
# an article, then paragraphs of lines under 80 characters (CPack indents them by one). No
# CPACK_PACKAGE_DESCRIPTION_SUMMARY: CPack would put it above every package's description.
set(fab_about_fabcore
  "fabcore is the geometry core that biofab and devfab share: a half-edge\n"
  "mesh with validation, mesh input and output (OBJ, OFF, PLY), a KD-tree,\n"
  "and sparse Cholesky factorisation and least squares on CHOLMOD.")
set(fab_about_biofab
  "biofab simulates the fusion of 3D-bioprinted cell spheroids with smoothed\n"
  "particle hydrodynamics: an elastic-plastic solid or a visco-elastic fluid,\n"
  "Lennard-Jones attraction and adhesion between spheroids, and the\n"
  "morphology of the fused doublet.")
set(fab_about_devfab
  "devfab approximates a triangle mesh by ruling patches, developable strips\n"
  "whose straight rulings follow the curvature, to cut from paper, cardboard\n"
  "or plywood. It prepares the mesh, computes its curvature, a\n"
  "curvature-aligned cross-field and the paths that follow it.")
set(fab_synopsis_fabcore "geometry core of the fabrication toolkit")
set(fab_synopsis_biofab "SPH simulation of bioprinted cell spheroid fusion")
set(fab_synopsis_devfab "developable ruling patches approximating triangle meshes")

foreach(lib fabcore biofab devfab)
  string(TOUPPER "LIB${lib}0" runtime)
  string(TOUPPER "LIB${lib}-DEV" dev)
  string(CONCAT about ${fab_about_${lib}})
  set(CPACK_DEBIAN_${runtime}_PACKAGE_NAME "lib${lib}0")
  set(CPACK_DEBIAN_${runtime}_PACKAGE_SECTION "libs")
  set(CPACK_DEBIAN_${runtime}_PACKAGE_CONTROL_EXTRA "${fab_ldconfig_dir}/triggers")
  set(CPACK_DEBIAN_${runtime}_DESCRIPTION
      "${fab_synopsis_${lib}} - shared library\n${about}\n\nThis package holds the shared library.")
  set(CPACK_DEBIAN_${dev}_PACKAGE_NAME "lib${lib}-dev")
  set(CPACK_DEBIAN_${dev}_PACKAGE_SECTION "libdevel")
  set(CPACK_DEBIAN_${dev}_PACKAGE_DEPENDS "lib${lib}0 (= ${PROJECT_VERSION}), ${fab_dev_depends_${lib}}")
  set(CPACK_DEBIAN_${dev}_DESCRIPTION
      "${fab_synopsis_${lib}} - development files\n${about}\n\nThis package holds the headers and the CMake package:\nfind_package(${lib}) gives the target ${lib}::${lib}.")
endforeach()

string(CONCAT about ${fab_about_fabcore})
set(fab_tools_fabcore "fabcore-info reads OBJ, OFF or PLY meshes and prints their validation\nreport and measures.")
if(TARGET fabcore-bench)
  string(APPEND fab_tools_fabcore " fabcore-bench times the KD-tree against nanoflann\nand the sparse Cholesky solver.")
endif()
set(CPACK_DEBIAN_FABCORE-TOOLS_PACKAGE_NAME "fabcore-tools")
set(CPACK_DEBIAN_FABCORE-TOOLS_DESCRIPTION
    "mesh validation report and measures, fabcore benchmarks\n${about}\n\n${fab_tools_fabcore}")

string(CONCAT about ${fab_about_biofab})
set(fab_tools_biofab "The biofab command runs a scene file and writes the particles of every\nframe (PLY), the morphology per frame (CSV) and a run report (JSON).")
if(TARGET biofab-bench)
  string(APPEND fab_tools_biofab "\nbiofab-bench compares the implicit integrator with explicit\nsub-stepping.")
endif()
set(CPACK_DEBIAN_BIOFAB-TOOLS_PACKAGE_NAME "biofab-tools")
set(CPACK_DEBIAN_BIOFAB-TOOLS_DESCRIPTION
    "command-line simulator of bioprinted cell spheroid fusion\n${about}\n\n${fab_tools_biofab}")

string(CONCAT about ${fab_about_devfab})
set(CPACK_DEBIAN_DEVFAB-TOOLS_PACKAGE_NAME "devfab-tools")
set(CPACK_DEBIAN_DEVFAB-TOOLS_DESCRIPTION
    "command-line tool for developable ruling patches of meshes\n${about}\n\nThe devfab command writes the cross-field, its singularities and the\ntraced paths of a mesh, and generates procedural test surfaces.")

# Inter-package dependencies that dpkg-shlibdeps cannot see (our own libraries are not
# installed while the packages are built).
set(CPACK_COMPONENT_LIBBIOFAB0_DEPENDS libfabcore0)
set(CPACK_COMPONENT_LIBDEVFAB0_DEPENDS libfabcore0)
set(CPACK_COMPONENT_BIOFAB-TOOLS_DEPENDS libbiofab0)
set(CPACK_COMPONENT_DEVFAB-TOOLS_DEPENDS libdevfab0)
set(CPACK_COMPONENT_FABCORE-TOOLS_DEPENDS libfabcore0)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "${CMAKE_BINARY_DIR}/core" "${CMAKE_BINARY_DIR}/biofab" "${CMAKE_BINARY_DIR}/devfab")
include(CPack)
