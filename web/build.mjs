// build.mjs: bundle web/src into ONE file, netsim/serve/static/app.js (+ app.css), minified.
// The output is deterministic (no timestamps, no absolute paths, pinned esbuild in
// package-lock.json): tests/serve/test_bundle.py rebuilds it and compares the bytes.
import { build } from "esbuild";
import { fileURLToPath } from "node:url";
import path from "node:path";

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.env.NETSIM_STATIC || path.join(here, "..", "netsim", "serve", "static");

await build({
  entryPoints: [path.join(here, "src", "main.js")],
  bundle: true,
  minify: true,
  format: "iife",
  target: ["es2020"],
  legalComments: "eof",       // the libraries' licence notices, kept at the end of the file
  charset: "utf8",
  outfile: path.join(out, "app.js"),   // app.css beside it (the imported CSS)
  absWorkingDir: here,
  logLevel: "warning",
});
