# egomi_parquet: a minimal Apache Parquet writer, and a reader of exactly what it writes, for
# the LeRobot v2.1 datasets (README.md). libzstd is the only dependency.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(egomi_parquet STATIC
  schema.cpp
  thrift_compact.cpp
  rle_hybrid.cpp
  file_metadata.cpp
  compression.cpp
  column_chunk_encoder.cpp
  writer.cpp
  reader.cpp)
target_include_directories(egomi_parquet PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(egomi_parquet PRIVATE PkgConfig::ZSTD)
target_compile_definitions(egomi_parquet PRIVATE EGOMI_PARQUET_VERSION="${PROJECT_VERSION}")
target_compile_features(egomi_parquet PUBLIC cxx_std_20)
set_target_properties(egomi_parquet PROPERTIES POSITION_INDEPENDENT_CODE ON)
egomi_warnings(egomi_parquet)
