# plots: figures from data (the bounds module, progress.csv and estimates-study.csv logs), drawn by
# gnuplot through gnuplot-iostream. Depends on bounds and common/ only.
add_library(m3po_plots
  bound_plot.cc
  compare.cc
  contour.cc
  eps_grid.cc
  curves.cc
  progress_log.cc
  render.cc
  scale.cc
  study.cc
)
target_include_directories(m3po_plots PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(m3po_plots PUBLIC m3po_common m3po_bounds PRIVATE Boost::iostreams Boost::filesystem)
