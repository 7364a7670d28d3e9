# deploy/: install layout, systemd units, sysusers/tmpfiles snippets and the Debian package.
#   cmake --install build/release --prefix /usr   (config goes to /etc/fuzzynav)
#   cpack --config build/release/CPackConfig.cmake -G DEB
include(GNUInstallDirs)

set(FUZZYNAV_USER fuzzynav)
set(FUZZYNAV_BINDIR ${CMAKE_INSTALL_FULL_BINDIR})
set(FUZZYNAV_DOCDIR ${CMAKE_INSTALL_FULL_DOCDIR})
# /etc/fuzzynav for the /usr prefix (GNUInstallDirs maps sysconfdir of /usr to /etc).
set(FUZZYNAV_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/fuzzynav)
set(FUZZYNAV_UNITDIR ${CMAKE_INSTALL_PREFIX}/lib/systemd/system)

foreach(unit fuzzynavd.service fuzzynavd@.service)
  configure_file(systemd/${unit}.in ${CMAKE_CURRENT_BINARY_DIR}/${unit} @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${unit} DESTINATION ${FUZZYNAV_UNITDIR} COMPONENT service)
endforeach()
install(FILES systemd/fuzzynav.sysusers DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/sysusers.d
        RENAME fuzzynav.conf COMPONENT service)
install(FILES systemd/fuzzynav.tmpfiles DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/tmpfiles.d
        RENAME fuzzynav.conf COMPONENT service)

foreach(tool fuzzynavd fuzzynav-ctl fuzzynav-viz fuzzynav-sim fuzzynav-replay fuzzynav-fis)
  if(TARGET ${tool})
    install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT service)
  endif()
endforeach()

# The shipped configuration, laid out as in the source tree (relative paths inside stay valid).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${FUZZYNAV_CONFDIR} COMPONENT service)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT service)
# The development PKI script (README, Security): installed it finds its templates in
# /etc/fuzzynav/security (the shipped config above) and writes ./pki.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/deploy/pki/make-dev-pki.sh
        DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzynav/pki COMPONENT service)

# --- Debian package ---------------------------------------------------------------------------
configure_file(debian/postinst.in ${CMAKE_CURRENT_BINARY_DIR}/debian/postinst @ONLY)
configure_file(debian/prerm.in ${CMAKE_CURRENT_BINARY_DIR}/debian/prerm @ONLY)
configure_file(debian/postrm.in ${CMAKE_CURRENT_BINARY_DIR}/debian/postrm @ONLY)
file(GLOB_RECURSE _conf RELATIVE ${PROJECT_SOURCE_DIR}/config CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/config/*)
set(_conffiles "")
foreach(f ${_conf})
  string(APPEND _conffiles "${FUZZYNAV_CONFDIR}/${f}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles "${_conffiles}")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME fuzzynav)
set(CPACK_PACKAGE_VENDOR "fuzzynav")
set(CPACK_PACKAGE_CONTACT "fuzzynav maintainers <maintainers@fuzzynav.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # dpkg-shlibdeps declares the shared-library deps
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_BINARY_DIR}/debian/postinst ${CMAKE_CURRENT_BINARY_DIR}/debian/prerm
    ${CMAKE_CURRENT_BINARY_DIR}/debian/postrm ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
