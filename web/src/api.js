// api.js: the page's only door to `netsim serve` (the HTTP API of netsim/serve/API.md).
//
// Every /api request carries the token the server printed (it arrives in the page's URL,
// ?token=...) in the X-Netsim-Token header. POST bodies carry this tab's `client` id and a
// `seq` that grows per endpoint: the server cancels an older request of the same client and
// endpoint when a newer one arrives and answers the old one 409 {"stale": true}, which the
// page ignores (a newer answer is on its way).

const token = new URLSearchParams(location.search).get("token") || "";
const client = Math.random().toString(36).slice(2) + Date.now().toString(36);
const seqs = {};      // endpoint -> the last seq sent
const STALE = null;   // what post() returns for a superseded (409) or out-of-order answer

function decode(x) {
  // Arrays the server sent as bytes ({"f64": base64 of little-endian float64s}, asked for
  // with `binary: true`: formatting 54 000 floats as JSON text costs the server more than
  // the rail model's simulation) become Float64Arrays, which uPlot plots as they are.
  if (Array.isArray(x)) return x.map(decode);
  if (x && typeof x === "object") {
    if (typeof x.f64 === "string" && Object.keys(x).length === 1) {
      const bin = atob(x.f64);
      const bytes = new Uint8Array(bin.length);
      for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
      return new Float64Array(bytes.buffer);
    }
    for (const k of Object.keys(x)) x[k] = decode(x[k]);
  }
  return x;
}

async function answer(resp) {
  // The JSON body of a response; a refusal (4xx/5xx other than 409) becomes an Error
  // carrying the server's message, so the page can show it in its status line.
  let body = null;
  try { body = await resp.json(); } catch (_) { /* not JSON: say the status */ }
  if (!resp.ok) throw new Error((body && body.error) || `HTTP ${resp.status}`);
  return decode(body);
}

export async function get(endpoint, params = {}) {
  const q = new URLSearchParams(params).toString();
  const resp = await fetch(`/api/${endpoint}${q ? "?" + q : ""}`,
    { headers: { "X-Netsim-Token": token } });
  return answer(resp);
}

export async function post(endpoint, body) {
  // POST body to /api/endpoint; resolves to the JSON answer, or to STALE (null) when a newer
  // request of this endpoint was sent meanwhile (its answer would only overwrite a newer one).
  const seq = (seqs[endpoint] || 0) + 1;
  seqs[endpoint] = seq;
  const resp = await fetch(`/api/${endpoint}`, {
    method: "POST",
    headers: { "Content-Type": "application/json", "X-Netsim-Token": token },
    body: JSON.stringify({ ...body, client, seq }),
  });
  if (resp.status === 409) return STALE;
  const data = await answer(resp);
  return seq === seqs[endpoint] ? data : STALE;
}
