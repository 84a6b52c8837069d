# cmake --install <build> --prefix DIR: the programs under DIR/bin, the
# shipped data, the plot and report scripts and the docs under
# DIR/share/fowtccd. The layout is fixed (not GNUInstallDirs): an installed
# fowtccd finds its data at <its dir>/../share/fowtccd/data
# (core/util/paths.h), so the prefix can be moved as a whole.
install(TARGETS fowtccd fowtccd_bench RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION share/fowtccd/data)
file(GLOB FOWTCCD_PLOT_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts/plot_*.py)
install(PROGRAMS ${FOWTCCD_PLOT_SCRIPTS}
                 ${PROJECT_SOURCE_DIR}/scripts/store_report.py
                 ${PROJECT_SOURCE_DIR}/scripts/paper_report.py
        DESTINATION share/fowtccd/scripts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION share/fowtccd/docs
        USE_SOURCE_PERMISSIONS)
