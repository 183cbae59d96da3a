# common: the ground floor of shared plumbing (files, numbers, INI, CSV, binary
# formats, seeds). Depends on nothing of ours; every other library may use it.
add_library(m3po_common
  byte_io.cc
  csv.cc
  csv_log.cc
  file_io.cc
  file_lock.cc
  ini.cc
  number_format.cc
  seed.cc
  text.cc
)
target_include_directories(m3po_common PUBLIC ${PROJECT_SOURCE_DIR})
