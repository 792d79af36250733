// schema.js: completion from netsim's own JSON Schema (GET /api/schema), with no list of
// element types or keys of its own, so a new element type in the library shows up here
// without a change.
//
// Two small pieces:
//   yamlContext(text, pos): where the cursor is in the YAML (the path of keys from the root,
//     whether a key or a value is being typed, and the keys already written beside it), read
//     from indentation and flow brackets ({...}, [...]) of the text before the cursor;
//   suggest(schema, ctx): walk the schema down that path (properties, additionalProperties,
//     items, $ref, allOf/anyOf/oneOf, and if/then chosen by the sibling keys, e.g. an
//     element's `type`) and list the keys or the enum/const values found there.

const KEY_RE = /^\s*(-\s+)?([^\s#:{}\[\],"'][^#:{}\[\],]*?|"[^"]*"|'[^']*')\s*:(?:\s+|$)(.*)$/;

function stripComment(s) {
  // the text before a " #" comment, outside quotes
  let q = null;
  for (let i = 0; i < s.length; i++) {
    const c = s[i];
    if (q) { if (c === q) q = null; continue; }
    if (c === '"' || c === "'") q = c;
    else if (c === "#" && (i === 0 || /\s/.test(s[i - 1]))) return s.slice(0, i);
  }
  return s;
}

const unquote = (k) => k.replace(/^(["'])(.*)\1$/, "$2").trim();
const indentOf = (line) => line.match(/^ */)[0].length;

function openFlowStart(text, pos) {
  // The offset of the line holding the outermost flow bracket still open at pos (a flow
  // mapping written over several lines), or -1 when the cursor is not inside one.
  let depth = 0, start = -1, q = null, comment = false;
  for (let i = 0; i < pos; i++) {
    const c = text[i];
    if (c === "\n") { comment = false; continue; }
    if (comment) continue;
    if (q) { if (c === q) q = null; continue; }
    if (c === '"' || c === "'") q = c;
    else if (c === "#" && (i === 0 || /\s/.test(text[i - 1]))) comment = true;
    else if (c === "{" || c === "[") { if (depth++ === 0) start = text.lastIndexOf("\n", i) + 1; }
    else if ((c === "}" || c === "]") && depth > 0) depth--;
  }
  return depth > 0 ? start : -1;
}

function blockParents(lines, row, indent) {
  // The keys of the block mappings (and "[]" for block sequence items) enclosing a line at
  // `indent` on line `row`, root first, found by walking up to lines of smaller indentation;
  // with each, the row of the line that opens it (to read the keys of its mapping).
  const path = [], rows = [];
  let limit = indent;
  for (let i = row - 1; i >= 0 && limit > 0; i--) {
    const raw = stripComment(lines[i]);
    if (!raw.trim()) continue;
    const ind = indentOf(raw);
    if (ind >= limit) continue;
    const m = raw.match(KEY_RE);
    const dash = /^\s*-(\s|$)/.test(raw);
    if (m && !m[3].trim()) { path.unshift(unquote(m[2])); rows.unshift(i); }   // "key:" opening a block
    if (dash) { path.unshift("[]"); rows.unshift(-1); }
    limit = ind;
  }
  return { path, rows };
}

function childSiblings(lines, row) {
  // the keys (-> scalars) of the block mapping opened by the "key:" line `row`
  const ind = indentOf(lines[row]);
  for (let i = row + 1; i < lines.length; i++) {
    const raw = stripComment(lines[i]);
    if (!raw.trim()) continue;
    return indentOf(raw) > ind ? blockSiblings(lines, i, indentOf(raw), true) : {};
  }
  return {};
}

function blockSiblings(lines, row, indent, self = false) {
  // key -> scalar of the block mapping the line `row` belongs to (same indentation, up and
  // down to the first line of smaller indentation)
  const sib = {};
  const take = (i) => {
    const raw = stripComment(lines[i]);
    if (!raw.trim()) return true;
    const ind = indentOf(raw);
    if (ind < indent) return false;
    const m = ind === indent && raw.match(KEY_RE);
    if (m) sib[unquote(m[2])] = m[3].trim().replace(/^(["'])(.*)\1$/, "$2");
    return true;
  };
  for (let i = row - 1; i >= 0 && take(i); i--);
  for (let i = self ? row : row + 1; i < lines.length && take(i); i++);
  return sib;
}

function flowScan(seg) {
  // Scan one logical line (from its indentation to the cursor): the keys entered through
  // flow brackets, whether the cursor is at a key, and where the innermost frame starts.
  const frames = [{ kind: "block", start: -1 }];
  const path = [], starts = [];   // starts: where each entered frame's text begins
  let tok = "", q = null, atKey = true;
  for (let i = 0; i < seg.length; i++) {
    const c = seg[i], top = frames[frames.length - 1];
    if (q) { if (c === q) q = null; tok += c; continue; }
    if (c === '"' || c === "'") { q = c; tok += c; continue; }
    if (c === ":" && (i + 1 >= seg.length || /[\s,\]}]/.test(seg[i + 1]) || top.kind === "map")) {
      top.key = unquote(tok); atKey = false; tok = ""; continue;
    }
    if (c === "{" || c === "[") {
      path.push(top.kind === "seq" ? "[]" : top.key);
      starts.push(c === "{" ? i + 1 : -1);
      frames.push({ kind: c === "{" ? "map" : "seq", start: i });
      atKey = c === "{"; tok = ""; continue;
    }
    if (c === "}" || c === "]") { frames.pop(); path.pop(); starts.pop(); atKey = false; tok = ""; continue; }
    if (c === ",") { atKey = top.kind === "map"; top.key = undefined; tok = ""; continue; }
    if (c === "-" && !tok.trim() && top.kind === "block") { path.push("[]"); starts.push(-1); continue; }
    tok += c;
  }
  const top = frames[frames.length - 1];
  if (top.kind === "seq") atKey = false;
  return { path, starts, atKey, key: atKey ? null : top.key, frame: top };
}

function flowSiblings(text) {
  // key -> scalar at depth 0 of a flow mapping's text (from just after its "{")
  const sib = {};
  let depth = 0, part = "", q = null;
  const flush = () => {
    const m = part.match(/^\s*([^:]+?)\s*:\s*(.*?)\s*$/s);
    if (m) sib[unquote(m[1])] = m[2].replace(/^(["'])(.*)\1$/, "$2");
    part = "";
  };
  for (const c of text) {
    if (q) { if (c === q) q = null; part += c; continue; }
    if (c === '"' || c === "'") { q = c; part += c; continue; }
    if (c === "{" || c === "[") depth++;
    if (c === "}" || c === "]") { if (depth === 0) break; depth--; }
    if (c === "," && depth === 0) { flush(); continue; }
    if (c === "\n") continue;
    part += c;
  }
  flush();
  return sib;
}

export function yamlContext(text, pos) {
  // Where pos is: {path, levels, atKey, key, siblings, root}. path: keys from the root to
  // the mapping (or sequence, "[]") being written in; levels[i]: the keys (-> scalar text)
  // of the mapping that is path[i]'s value (they choose if/then branches, e.g. an
  // element's type); siblings: the last of them, the mapping at the cursor; atKey: a key is
  // being typed (else the value of `key`); root: the top-level keys (e.g. `domain`).
  const flowAt = openFlowStart(text, pos);
  const lineStart = flowAt >= 0 ? flowAt : text.lastIndexOf("\n", pos - 1) + 1;
  const lines = text.split("\n");
  const row = text.slice(0, lineStart).split("\n").length - 1;
  const seg = text.slice(lineStart, pos);
  const indent = indentOf(seg);
  const dashes = seg.slice(indent).match(/^(-\s+)*/)[0];
  const scan = flowScan(seg.slice(indent));
  const block = blockParents(lines, row, indent);
  const flowText = (start) => flowSiblings(text.slice(lineStart + indent + start));
  const root = blockSiblings(lines, 0, 0, true);
  const levels = [...block.rows.map((r) => (r >= 0 ? childSiblings(lines, r) : {})),
                  ...scan.starts.map((st) => (st >= 0 ? flowText(st) : {}))];
  const siblings = scan.frame.kind === "map" ? flowText(scan.frame.start + 1)
    : scan.frame.kind === "seq" ? {} : blockSiblings(lines, row, indent + dashes.length, true);
  if (levels.length) levels[levels.length - 1] = siblings;
  return { path: [...block.path, ...scan.path], levels, atKey: scan.atKey, key: scan.key, siblings, root };
}

// ---- the schema walk ----

function lookup(root, ref) {
  // a local "#/$defs/name" reference
  return ref.replace(/^#\/?/, "").split("/").filter(Boolean)
    .reduce((s, k) => (s ? s[k.replace(/~1/g, "/").replace(/~0/g, "~")] : undefined), root);
}

function matches(cond, obj) {
  // Does the mapping `obj` (key -> scalar text) satisfy an `if`? Only required keys and
  // const/enum of properties are judged: what the netlist schema's if/then use.
  for (const k of cond.required || []) if (!(k in obj)) return false;
  for (const [k, p] of Object.entries(cond.properties || {})) {
    if (!(k in obj) || typeof p !== "object") continue;
    if ("const" in p && String(p.const) !== obj[k]) return false;
    if (p.enum && !p.enum.map(String).includes(obj[k])) return false;
  }
  return true;
}

function expand(root, s, obj, out = []) {
  // s with the schemas it is made of (refs, allOf/anyOf/oneOf, the if/then that obj meets)
  while (s && s.$ref) s = lookup(root, s.$ref);
  if (!s || typeof s !== "object" || out.includes(s)) return out;
  out.push(s);
  for (const k of ["allOf", "anyOf", "oneOf"]) for (const sub of s[k] || []) expand(root, sub, obj, out);
  if (s.if && s.then && matches(s.if, obj)) expand(root, s.then, obj, out);
  return out;
}

function child(schemas, key) {
  // the schemas of `key` ("[]": an item) in any of these
  const out = [];
  for (const s of schemas) {
    if (key === "[]") { if (s.items && typeof s.items === "object") out.push(s.items); continue; }
    if (s.properties && key in s.properties) { out.push(s.properties[key]); continue; }
    const pat = Object.entries(s.patternProperties || {}).find(([re]) => new RegExp(re).test(key));
    if (pat) out.push(pat[1]);
    else if (s.additionalProperties && typeof s.additionalProperties === "object") out.push(s.additionalProperties);
  }
  return out;
}

function walk(root, ctx, path) {
  // the expanded schemas at `path`; the last level sees the siblings, the root its keys
  let here = expand(root, root, path.length ? ctx.root : ctx.siblings);
  path.forEach((key, i) => {
    const obj = (ctx.levels && ctx.levels[i]) || {};
    here = child(here, key).flatMap((s) => expand(root, s, obj));
  });
  return here;
}

function thenDescription(schemas, key, value) {
  // the description of the if/then branch chosen by key = value (an element type's
  // "damper: translational, kind D"), to show beside the completion
  for (const s of schemas) {
    const p = s.if && s.if.properties && s.if.properties[key];
    if (p && p.const === value && s.then && s.then.description) return s.then.description;
  }
  return undefined;
}

export function suggest(root, ctx) {
  // Completion options {label, type, detail, boost} for the context from yamlContext.
  const here = walk(root, ctx, ctx.path);
  const seen = new Map();
  const add = (label, type, detail, boost = 0) => {
    const o = seen.get(label);
    if (detail && detail.startsWith(`${label}: `)) detail = detail.slice(label.length + 2);   // "damper: translational, kind D"
    if (o) { o.boost += 1; if (!o.detail && detail) o.detail = detail; return; }
    seen.set(label, { label, type, detail, boost });
  };
  if (ctx.atKey) {
    for (const s of here) for (const [k, p] of Object.entries(s.properties || {})) {
      if (k in ctx.siblings) continue;
      const d = p && (p.description || (p.$ref && (lookup(root, p.$ref) || {}).description));
      add(k, "property", d && d.length > 60 ? d.slice(0, 57) + "…" : d);
    }
  } else if (ctx.key !== undefined && ctx.key !== null) {
    const levels = (ctx.levels || []).slice(0, -1).concat([{}]);
    const parents = walk(root, { ...ctx, levels, siblings: {} }, ctx.path);
    for (const s of child(here, ctx.key).flatMap((c) => expand(root, c, {}))) {
      for (const v of s.enum || []) add(String(v), "enum", thenDescription(parents, ctx.key, v));
      if ("const" in s) add(String(s.const), "constant", thenDescription(parents, ctx.key, s.const));
      if (s.type === "boolean") { add("true", "keyword"); add("false", "keyword"); }
    }
    // values that pick an if/then branch (a waveform's shape is only named in its ifs)
    for (const s of parents) {
      const p = s.if && s.if.properties && s.if.properties[ctx.key];
      if (p && "const" in p) add(String(p.const), "enum", s.then && s.then.description);
    }
  } else {
    for (const s of here) for (const v of s.enum || []) add(String(v), "enum");
  }
  return [...seen.values()];
}
