# Checks on drawn images (PNG header, SVG well-formedness via xmllint), shared
# by the plots tests and the plot command's CLI tests.
add_library(m3po_plots_test_support image_check.cc)
target_link_libraries(m3po_plots_test_support PUBLIC m3po_test_support)

m3po_add_test(plots_test
  SOURCES bound_plot_test.cc compare_test.cc contour_test.cc curves_test.cc
          eps_grid_test.cc progress_log_test.cc render_test.cc scale_test.cc study_test.cc
  LIBS m3po_plots m3po_plots_test_support)
