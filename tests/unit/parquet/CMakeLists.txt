# Unit tests of egomi_parquet: golden bytes of the Thrift compact protocol and the level
# encoding, a tiny file checked byte by byte, round trips, and corrupt-file rejections.
egomi_add_test(NAME parquet_thrift_compact_test SOURCES thrift_compact_test.cpp
  LIBS egomi_parquet LABEL unit)
egomi_add_test(NAME parquet_rle_hybrid_test SOURCES rle_hybrid_test.cpp
  LIBS egomi_parquet LABEL unit)
egomi_add_test(NAME parquet_file_test SOURCES file_test.cpp parquet_test_files.cpp
  LIBS egomi_parquet LABEL unit)
egomi_add_test(NAME parquet_corrupt_file_test SOURCES corrupt_file_test.cpp parquet_test_files.cpp
  LIBS egomi_parquet LABEL unit)
