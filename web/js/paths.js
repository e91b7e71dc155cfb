// Field paths as the API names them: `gear_pairs.3rd.backlash_um`,
// `excitation.orders[0].amplitude_rpm`. Shared by the form (binding inputs to the
// configuration object) and the error display (finding the input a problem names).

/** Splits a path into keys and array indices: `a.b[2].c` -> ['a', 'b', 2, 'c']. */
export function parsePath(path) {
  const parts = [];
  for (const piece of String(path).split('.')) {
    if (piece === '') continue;
    const re = /([^[\]]+)|\[(\d+)\]/g;
    let m;
    while ((m = re.exec(piece)) !== null) {
      parts.push(m[2] !== undefined ? Number(m[2]) : m[1]);
    }
  }
  return parts;
}

/** Joins keys and indices back into the API's notation. */
export function formatPath(parts) {
  let out = '';
  for (const p of parts) {
    if (typeof p === 'number') out += `[${p}]`;
    else out += out ? `.${p}` : p;
  }
  return out;
}

/** Normal form of a path string, so that `a.b.[0]` and `a.b[0]` compare equal. */
export function normalisePath(path) {
  return formatPath(parsePath(path));
}

/** The value at a path, or undefined. */
export function getPath(obj, path) {
  let v = obj;
  for (const p of parsePath(path)) {
    if (v == null) return undefined;
    v = v[p];
  }
  return v;
}

/** Sets the value at a path, creating objects on the way. */
export function setPath(obj, path, value) {
  const parts = parsePath(path);
  let v = obj;
  for (let i = 0; i < parts.length - 1; i++) {
    const p = parts[i];
    if (v[p] == null || typeof v[p] !== 'object') v[p] = typeof parts[i + 1] === 'number' ? [] : {};
    v = v[p];
  }
  v[parts[parts.length - 1]] = value;
}

/** The path without its last segment ('' for a top-level key). */
export function parentPath(path) {
  const parts = parsePath(path);
  parts.pop();
  return formatPath(parts);
}

/** A string usable as an element id for a path. */
export function pathId(path) {
  return 'f-' + normalisePath(path).replace(/[^A-Za-z0-9_-]/g, '_');
}
