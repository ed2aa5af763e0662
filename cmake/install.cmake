# `cmake --install BUILD --prefix P`: the binary in P/bin, the bundled data in P/share/handforge/
# (models, generator configs, the LibHand rig with its NOTICE.md). core/data_dir.cpp finds the data
# at ../share/handforge from the binary, so these two destinations must keep that relation.
install(TARGETS handforge RUNTIME DESTINATION bin)
install(DIRECTORY assets/models assets/configs DESTINATION share/handforge)
install(DIRECTORY assets/third_party/libhand DESTINATION share/handforge/third_party)

# The Debian package (scripts/package.sh): dpkg-shlibdeps derives the Depends line from the shared
# libraries the binary links (Debian's packages of docs/design.md §2).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME handforge)
set(CPACK_PACKAGE_VENDOR handforge)
set(CPACK_PACKAGE_CONTACT "handforge maintainers <handforge@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "3D hand pose from depth: renderer, dataset generator, annotator, forest estimators")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
