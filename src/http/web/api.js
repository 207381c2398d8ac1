// The service's public API, called as any other program calls it: JSON in,
// JSON out, and on failure the API's own error body. No other host is ever
// contacted: every URL is resolved against the one base given.

/** An answer other than 2xx, carrying the API's error body. */
export class ApiError extends Error {
  /**
   * @param {number} status the HTTP status
   * @param {object|null} body the parsed JSON body, `{ error: { code, message, field, ... } }`
   */
  constructor(status, body) {
    const error = body && body.error ? body.error : null;
    super(error && error.message ? error.message : `the service answered HTTP ${status}`);
    this.name = "ApiError";
    this.status = status;
    this.body = body;
    this.code = error && error.code ? error.code : "";
    // null where no field is to blame, as in the API's own error bodies
    this.field = error && error.field ? error.field : null;
  }
}

/** The JSON answer of a request, or an ApiError with the API's error body. */
async function exchange(url, init) {
  const response = await fetch(url, init);
  const text = await response.text();
  let json = null;
  try {
    json = JSON.parse(text);
  } catch (_) {
    json = null;
  }
  if (!response.ok) throw new ApiError(response.status, json);
  if (json === null) throw new ApiError(response.status, null);
  return json;
}

/** A client of the service at `base`, an absolute URL (the service's root). */
export function apiClient(base) {
  const root = new URL(base);
  return {
    base: root.href,
    /** GET `path` with the query parameters `params` (values are sent as given). */
    get(path, params = {}, signal = undefined) {
      const url = new URL(path.replace(/^\/+/, ""), root);
      for (const [key, value] of Object.entries(params)) {
        if (value !== undefined && value !== null) url.searchParams.set(key, String(value));
      }
      return exchange(url, { method: "GET", headers: { accept: "application/json" }, signal });
    },
    /** POST the JSON `body` to `path`. */
    post(path, body, signal = undefined) {
      const url = new URL(path.replace(/^\/+/, ""), root);
      return exchange(url, {
        method: "POST",
        headers: { accept: "application/json", "content-type": "application/json" },
        body: JSON.stringify(body),
        signal,
      });
    },
  };
}
