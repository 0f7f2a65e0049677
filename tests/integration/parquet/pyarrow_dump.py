#!/usr/bin/python3
"""pyarrow_dump.py FILE...: what pyarrow sees in Parquet files, as JSON on stdout.

{"files": [{"path", "schema": ["name: arrow type", ...], "num_row_groups", "num_rows",
            "metadata": {key: value}, "columns": {name: [cell, ...]}}]}
Cells: float32 as 8 hex digits of the IEEE bits, lists of float32 as one string of those,
int64 as decimal strings, lists of int64 as arrays of decimal strings (the forms of
tests/readers/parquet_dump.mjs). Used by tests/integration/parquet when pyarrow is importable.
"""
import json
import struct
import sys

import pyarrow.parquet as pq


def float_bits(value):
    return struct.pack('>f', value).hex()


def cell(value):
    if isinstance(value, list):
        if all(isinstance(v, int) for v in value):
            return [str(v) for v in value]
        return ''.join(float_bits(v) for v in value)
    if isinstance(value, float):
        return float_bits(value)
    return str(value)


def dump(path):
    meta = pq.ParquetFile(path)
    table = meta.read()
    return {
        'path': path,
        'schema': [f'{f.name}: {f.type}{"" if f.nullable else " not null"}' for f in table.schema],
        'num_row_groups': meta.num_row_groups,
        'num_rows': table.num_rows,
        'metadata': {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()},
        'columns': {name: [cell(v) for v in table.column(name).to_pylist()]
                    for name in table.column_names},
    }


print(json.dumps({'files': [dump(p) for p in sys.argv[1:]]}))
