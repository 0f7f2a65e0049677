# egomi_parquet against independent readers: DuckDB (tests/readers/parquet_dump.mjs, needs
# `./egomi setup` for node_modules; skipped otherwise) and pyarrow when importable.
egomi_add_test(NAME parquet_independent_reader_test
  SOURCES independent_reader_test.cpp ${PROJECT_SOURCE_DIR}/tests/unit/parquet/parquet_test_files.cpp
  LIBS egomi_parquet nlohmann_json::nlohmann_json LABEL integration TIMEOUT 300)
target_compile_definitions(parquet_independent_reader_test PRIVATE
  EGOMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
