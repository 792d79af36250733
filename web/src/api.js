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

async function answer(resp) {
  // The JSON body of a response; a refusal (4xx/5xx other than 409) becomes an Error
  // carrying the server's message, so the page can show it in its status line.
  let body = null;
  try { body = await resp.json(); } catch (_) { /* not JSON: say the status */ }
  if (!resp.ok) throw new Error((body && body.error) || `HTTP ${resp.status}`);
  return body;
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
