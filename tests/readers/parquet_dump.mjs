#!/usr/bin/env node
// parquet_dump.mjs FILE...: prints, as one JSON document on stdout, what DuckDB (an
// independent Parquet reader, @duckdb/node-api pinned in package-lock.json) sees in each
// file, so that C++ tests can compare it with what they wrote.
//
// {"duckdb_version": "...", "files": [{
//    "path": "...",
//    "columns": [{"name": "observation.state", "type": "FLOAT[]"}, ...],   DESCRIBE
//    "parquet_schema": [{...}, ...],        parquet_schema(): one object per schema element
//    "parquet_metadata": [{...}, ...],      parquet_metadata(): one per row group x column
//    "file_metadata": {...},                parquet_file_metadata()
//    "key_value_metadata": [{"key": "...", "value": "..."}, ...],
//    "rows": [[cell, ...], ...]}]}          every row, cells in column order
//
// Cells are exact: FLOAT as the 8 hex digits of its IEEE-754 bits ("3f800000"), DOUBLE as 16,
// BIGINT (and other integers) as decimal strings; FLOAT[] as ONE string, the 8 hex digits of
// each element one after the other (compact for 100k-row files); BIGINT[] as an array of
// decimal strings, one per element (["-9223372036854775808", "0", "9007199254740993"]: every
// int64 exactly, which a JSON number could not carry past 2^53); other lists as arrays of
// cells; anything else as DuckDB's text. Other values in the metadata tables: BigInts as
// decimal strings.
// Exit status 1 and a message on stderr when DuckDB cannot read a file.
import { DuckDBInstance } from '@duckdb/node-api';

const f32 = new Float32Array(1);
const u32 = new Uint32Array(f32.buffer);
const f64 = new Float64Array(1);
const u64 = new BigUint64Array(f64.buffer);

function floatBits(value) {
  f32[0] = value;  // a DuckDB FLOAT arrives as a JS number holding the float32 exactly
  return u32[0].toString(16).padStart(8, '0');
}

function doubleBits(value) {
  f64[0] = value;
  return u64[0].toString(16).padStart(16, '0');
}

function bigintText(value) {
  // @duckdb/node-api gives BIGINT as a JS BigInt; a number would have lost bits beyond 2^53.
  if (typeof value !== 'bigint') throw new Error(`BIGINT arrived as ${typeof value}, not bigint`);
  return value.toString();
}

// type: DuckDB's type text from DESCRIBE ("FLOAT", "BIGINT", "FLOAT[]", ...).
function cell(value, type) {
  if (value === null || value === undefined) return null;
  if (type === 'FLOAT[]') return value.items.map(floatBits).join('');
  if (type === 'BIGINT[]') return value.items.map(bigintText);
  if (type.endsWith('[]')) {
    const inner = type.slice(0, -2);
    return value.items.map((v) => cell(v, inner));
  }
  if (type === 'FLOAT') return floatBits(value);
  if (type === 'DOUBLE') return doubleBits(value);
  if (typeof value === 'bigint' || typeof value === 'number') return String(value);
  return String(value);
}

function plain(value) {
  if (value === null || value === undefined) return null;
  if (typeof value === 'bigint') return value.toString();
  if (typeof value === 'number') return Number.isFinite(value) ? value : String(value);
  if (typeof value === 'string' || typeof value === 'boolean') return value;
  if (Array.isArray(value)) return value.map(plain);
  if (value.items) return value.items.map(plain);
  if (value.entries && typeof value.entries === 'object') {
    const out = {};
    for (const [k, v] of Object.entries(value.entries)) out[k] = plain(v);
    return out;
  }
  return String(value);
}

async function table(connection, sql) {
  const reader = await connection.runAndReadAll(sql);
  const names = reader.columnNames();
  return reader.getRows().map((row) => {
    const out = {};
    names.forEach((name, i) => { out[name] = plain(row[i]); });
    return out;
  });
}

function quote(text) {
  return `'${text.replaceAll("'", "''")}'`;
}

async function dump(connection, path) {
  const source = `read_parquet(${quote(path)})`;
  const columns = (await table(connection, `DESCRIBE SELECT * FROM ${source}`))
    .map((c) => ({ name: c.column_name, type: c.column_type }));
  const reader = await connection.runAndReadAll(`SELECT * FROM ${source}`);
  const rows = reader.getRows().map((row) => row.map((v, i) => cell(v, columns[i].type)));
  const file = quote(path);
  return {
    path,
    columns,
    parquet_schema: await table(connection, `SELECT * FROM parquet_schema(${file})`),
    parquet_metadata: await table(connection, `SELECT * FROM parquet_metadata(${file})`),
    file_metadata: (await table(connection, `SELECT * FROM parquet_file_metadata(${file})`))[0] ?? null,
    key_value_metadata: await table(connection,
      `SELECT decode(key) AS key, decode(value) AS value FROM parquet_kv_metadata(${file})`),
    rows,
  };
}

const paths = process.argv.slice(2);
if (paths.length === 0) {
  process.stderr.write('usage: parquet_dump.mjs FILE...\n');
  process.exit(2);
}
try {
  const instance = await DuckDBInstance.create(':memory:');
  const connection = await instance.connect();
  const version = (await table(connection, 'SELECT version() AS v'))[0].v;
  const files = [];
  for (const path of paths) files.push(await dump(connection, path));
  process.stdout.write(JSON.stringify({ duckdb_version: version, files }) + '\n');
} catch (error) {
  process.stderr.write(`parquet_dump: ${error.message ?? error}\n`);
  process.exit(1);
}
