// evasion playground: a scenario editor and viewer for the evasion-server JSON API.
// Plain JavaScript, no build step, no dependencies; talks only to this origin's /v1/*.
// The drawing follows `evasion render` (client/render.cc): pursuer path X then Y, evader
// tracks in +y, intercepts numbered in capture order, and its symlog scale
// sign(v)·log10(1 + |v|/c), c = the largest |y| of the start points (at least 1).
'use strict';

(() => {
  const SVGNS = 'http://www.w3.org/2000/svg';
  const TIMEOUT_MS = 20000;
  const PALETTE = ['#c0392b', '#1e8449', '#7d3c98', '#b9770e', '#273746', '#c2185b',
    '#117a8b', '#6d4c41'];
  const ALGORITHMS = ['ALGORITHM_UNSPECIFIED', 'ALGORITHM_EXACT', 'ALGORITHM_SEQ_GREC',
    'ALGORITHM_GREEDY', 'ALGORITHM_RANDOM_SAMPLING', 'ALGORITHM_EXHAUSTIVE'];
  const PURSUITS = ['PURSUIT_UNSPECIFIED', 'PURSUIT_MANHATTAN', 'PURSUIT_EUCLIDEAN'];
  // The example solved on load: six evaders around a pursuer at the origin, where the
  // paper's SEQ_GREC leaves much of the optimum (EXACT) on the table.
  const DEFAULT_SCENARIO = {
    pursuer: { x: 0, y: 0 },
    evaders: [{ x: -3, y: 2 }, { x: -1, y: 5 }, { x: 2, y: 5 }, { x: -4, y: 6 },
      { x: 3, y: -1 }, { x: -1, y: -3 }],
    u_min: 0.2,
    u_max: 0.6,
    algorithm: 'ALGORITHM_EXACT',
    pursuit: 'PURSUIT_MANHATTAN',
  };
  const BOUND_CURVE_MAX_N = 20000;  // larger n: the panel asks for the markers only
  const SYMLOG_AUTO_RATIO = 100;    // auto scale: symlog once values pass 100 c

  // Error keys shown next to an input: key -> the input's id.
  const FIELD_INPUTS = {
    u_min: 'u_min', u_max: 'u_max', algorithm: 'algorithm', pursuit: 'pursuit',
    seed: 'seed', delta: 'delta', compare: 'compare', method: 'method', n: 'bound-n',
    area: 'bound-area', area_max: 'bound-area', area_min: 'bound-area',
    delta_x: 'bound-dx', delta_y: 'bound-dy',
  };
  const SOURCE_LABEL = {
    strategy: 'solve', compare: 'compare', plan: 'plan', bound: 'bound', import: 'import',
  };

  const $ = (id) => document.getElementById(id);

  const state = {
    pursuers: [],
    evaders: [],
    extra: {},               // request fields the page passes through (seq_grec_max_passes)
    selected: null,          // {kind: 'pursuer' | 'evader', index}
    results: [],             // [{algorithm, request, response}], primary first
    stale: false,            // points were added or deleted since the results
    view: null,              // frozen plane view while dragging
    drag: null,
    press: null,             // a press on the background that may become a click
    errors: new Map(),       // key -> Map(source -> message)
    general: new Map(),      // source -> message
    plan: null,              // {request, response}
    planChanged: false,
    solveSeq: 0,
    solveCtl: null,
    solveTimer: 0,
    boundSeq: 0,
    boundTimer: 0,
    lastBoundKey: '',
  };

  // ---------------------------------------------------------------- small helpers

  function fmt(v, digits = 6) {
    if (typeof v !== 'number' || !Number.isFinite(v)) return String(v);
    if (v === 0) return '0';
    return String(Number(v.toPrecision(digits)));
  }

  // Tick and axis labels: short, with exponents for large or tiny magnitudes.
  function compact(v) {
    if (!Number.isFinite(v) || v === 0) return fmt(v);
    const a = Math.abs(v);
    if (a >= 1e6 || a < 1e-3) {
      return v.toExponential(2).replace(/\.?0+e/, 'e').replace('e+', 'e');
    }
    return fmt(v, 6);
  }

  // The ticks to label: `values` at pixel positions `px(v)`, dropping those closer than
  // `gap` pixels to one already kept; 0 first, then larger magnitudes (the decades).
  function spacedTicks(values, px, gap) {
    const order = [...values].sort((a, b) => (a === 0 ? -1 : b === 0 ? 1 : Math.abs(b) - Math.abs(a)));
    const kept = [];
    for (const v of order) {
      if (kept.every((k) => Math.abs(px(k) - px(v)) >= gap)) kept.push(v);
    }
    return kept.sort((a, b) => a - b);
  }

  function html(tag, attrs = {}, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'text') e.textContent = v;
      else if (k === 'class') e.className = v;
      else e.setAttribute(k, v === true ? '' : String(v));
    }
    for (const c of children) if (c !== null && c !== undefined) e.append(c);
    return e;
  }

  function svg(tag, attrs = {}, text) {
    const e = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (v !== undefined && v !== null) e.setAttribute(k, String(v));
    }
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function svgTitle(parent, text) {
    parent.append(svg('title', {}, text));
    return parent;
  }

  function shortName(name) {
    return String(name).replace(/^ALGORITHM_|^PURSUIT_|^PLAN_METHOD_/, '');
  }

  function round2(v) { return Math.round(v * 100) / 100; }

  // Round tick positions (1, 2 or 5 times a power of ten), as client/render.cc.
  function niceTicks(lo, hi, count = 6) {
    const span = hi - lo;
    if (!(span > 0) || !Number.isFinite(span)) return [lo];
    const raw = span / count;
    const power = 10 ** Math.floor(Math.log10(raw));
    let step = power * 10;
    for (const m of [1, 2, 5]) {
      if (power * m >= raw) { step = power * m; break; }
    }
    const ticks = [];
    for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9 && ticks.length < 25;
      t += step) {
      ticks.push(Math.abs(t) < step * 1e-9 ? 0 : t);
    }
    return ticks;
  }

  // The symlog transform of `evasion render --y-scale symlog` and its inverse.
  function symlog(v, c) { return Math.sign(v) * Math.log10(1 + Math.abs(v) / c); }
  function symexp(t, c) { return Math.sign(t) * c * (10 ** Math.abs(t) - 1); }
  // Ticks at 0 and ±10^k from the linear threshold up: one per decade, as render does.
  function symlogTicks(lo, hi, c) {
    const ticks = [];
    for (const sign of [-1, 1]) {
      for (let v = 10 ** Math.floor(Math.log10(c)); Number.isFinite(v) && ticks.length < 40;
        v *= 10) {
        const t = symlog(sign * v, c);
        if (t >= lo && t <= hi) ticks.push(sign * v);
        if (t > Math.max(Math.abs(lo), Math.abs(hi))) break;
      }
    }
    if (lo <= 0 && hi >= 0) ticks.push(0);
    return ticks.sort((a, b) => a - b);
  }

  function linearThreshold() {
    let c = 1;
    for (const p of state.pursuers) c = Math.max(c, Math.abs(p.y));
    for (const e of state.evaders) c = Math.max(c, Math.abs(e.y));
    return c;
  }

  function speedClass(speed, uMin, uMax) {
    const tol = 1e-9;
    if (Math.abs(speed - uMax) <= tol) return 'u-max';
    if (Math.abs(speed - uMin) <= tol) return 'u-min';
    return 'u-mid';
  }

  // ---------------------------------------------------------------- the API

  class ApiError extends Error {
    constructor(status, code, message, field) {
      super(message);
      this.status = status;
      this.code = code;
      this.field = field;
    }
  }

  // POST `body` as JSON to this origin's `path`. Resolves with the parsed answer; rejects
  // with ApiError {status, code, message, field} from the service's error body.
  async function callApi(path, body, signal) {
    const headers = {
      'Content-Type': 'application/json',
      'X-Request-Timeout-Ms': String(TIMEOUT_MS),
    };
    const token = $('token').value.trim();
    if (token) headers.Authorization = `Bearer ${token}`;
    const timeout = new AbortController();
    const timer = setTimeout(() => timeout.abort(), TIMEOUT_MS + 2000);
    if (signal) signal.addEventListener('abort', () => timeout.abort(), { once: true });
    let res;
    try {
      res = await fetch(path, {
        method: 'POST', headers, body: JSON.stringify(body), signal: timeout.signal,
        cache: 'no-store', credentials: 'same-origin',
      });
    } catch (e) {
      clearTimeout(timer);
      if (signal && signal.aborted) throw e;
      throw new ApiError(0, 'UNAVAILABLE', `cannot reach the server (${e.message})`);
    }
    const text = await res.text();
    clearTimeout(timer);
    let data = null;
    try { data = JSON.parse(text); } catch (_) { data = null; }
    if (!res.ok) {
      const ok = data && typeof data === 'object';
      throw new ApiError(res.status, ok && data.code ? data.code : `HTTP_${res.status}`,
        ok && data.message ? data.message : (text || res.statusText),
        ok && typeof data.field === 'string' && data.field !== '' ? data.field : undefined);
    }
    if (data === null) throw new ApiError(res.status, 'INTERNAL', 'the answer is not JSON');
    return data;
  }

  // ---------------------------------------------------------------- errors

  // The error key an API `field` belongs to: an input, a row of the points table, the
  // points list, or null (then the general area shows it).
  function errorKey(field) {
    if (!field) return null;
    if (FIELD_INPUTS[field] || field === 'evaders' || field === 'pursuers') return field;
    let m = /^(evaders|pursuers)\[(\d+)\]/.exec(field);
    if (m) {
      const list = m[1] === 'evaders' ? state.evaders : state.pursuers;
      return Number(m[2]) < list.length ? `${m[1]}[${m[2]}]` : m[1];
    }
    if (/^pursuer(\.|$)/.test(field)) return 'pursuers[0]';
    m = /^([a-z_]+)[.[]/.exec(field);
    if (m && (FIELD_INPUTS[m[1]] || m[1] === 'evaders' || m[1] === 'pursuers')) return m[1];
    return null;
  }

  function setError(source, err) {
    const prefix = source === 'compare' ? `${SOURCE_LABEL.compare}: ` : '';
    const key = errorKey(err.field);
    if (key) {
      if (!state.errors.has(key)) state.errors.set(key, new Map());
      state.errors.get(key).set(source, prefix + err.message);
    } else {
      const where = err.field ? ` (field ${err.field})` : '';
      const hint = err.status === 401 ? ' (the server wants a token: fill in "Bearer token")' : '';
      state.general.set(source,
        `${SOURCE_LABEL[source] || source}: ${err.message}${where}${hint}`);
    }
  }

  function clearErrors(source) {
    for (const m of state.errors.values()) m.delete(source);
    state.general.delete(source);
  }

  function messagesFor(key) {
    const m = state.errors.get(key);
    return m ? [...new Set(m.values())] : [];
  }

  function renderErrors() {
    for (const e of document.querySelectorAll('[data-error-for]')) {
      const key = e.getAttribute('data-error-for');
      const msgs = messagesFor(key);
      e.textContent = msgs.join('\n');
      e.hidden = msgs.length === 0;
      const input = FIELD_INPUTS[key] ? $(FIELD_INPUTS[key]) : null;
      if (input) input.setAttribute('aria-invalid', msgs.length ? 'true' : 'false');
    }
    const general = $('general-error');
    const lines = [...new Set(state.general.values())];
    general.textContent = lines.join('\n');
    general.hidden = lines.length === 0;
  }

  // ---------------------------------------------------------------- scenario <-> JSON

  function seedValue() {
    const s = $('seed').value.trim();
    return s === '' ? undefined : s;  // a string: proto3 JSON's form of uint64
  }

  function numberValue(id) {
    const s = $(id).value.trim();
    return s === '' ? undefined : Number(s);
  }

  function pointJson(p) { return { x: p.x, y: p.y }; }

  function strategyRequest(algorithm) {
    const r = {
      pursuer: pointJson(state.pursuers[0] || { x: 0, y: 0 }),
      evaders: state.evaders.map(pointJson),
      u_min: numberValue('u_min'),
      u_max: numberValue('u_max'),
      algorithm,
      pursuit: $('pursuit').value,
    };
    if (seedValue() !== undefined) r.seed = seedValue();
    if (numberValue('delta') !== undefined) r.delta = numberValue('delta');
    Object.assign(r, state.extra);
    for (const k of Object.keys(r)) if (r[k] === undefined) delete r[k];
    return r;
  }

  function planRequest() {
    const r = {
      pursuers: state.pursuers.map(pointJson),
      evaders: state.evaders.map(pointJson),
      u_min: numberValue('u_min'),
      u_max: numberValue('u_max'),
      pursuit: $('pursuit').value,
      method: $('method').value,
    };
    if (seedValue() !== undefined) r.seed = seedValue();
    for (const k of Object.keys(r)) if (r[k] === undefined) delete r[k];
    return r;
  }

  const IMPORT_FIELDS = {
    pursuer: 'pursuer', pursuers: 'pursuers', evaders: 'evaders', u_min: 'u_min',
    uMin: 'u_min', u_max: 'u_max', uMax: 'u_max', algorithm: 'algorithm',
    pursuit: 'pursuit', delta: 'delta', seed: 'seed', seq_grec_max_passes:
      'seq_grec_max_passes', seqGrecMaxPasses: 'seq_grec_max_passes', method: 'method',
  };

  function importNumber(v, what) {
    const n = typeof v === 'string' ? Number(v) : v;
    if (typeof n !== 'number' || !Number.isFinite(n)) {
      throw new Error(`${what} must be a finite number (got ${JSON.stringify(v)})`);
    }
    return n;
  }

  function importPoint(p, what) {
    if (p === null || typeof p !== 'object' || Array.isArray(p)) {
      throw new Error(`${what} must be an object {"x": .., "y": ..}`);
    }
    for (const k of Object.keys(p)) {
      if (k !== 'x' && k !== 'y') throw new Error(`${what} has an unknown field "${k}"`);
    }
    return { x: importNumber(p.x ?? 0, `${what}.x`), y: importNumber(p.y ?? 0, `${what}.y`) };
  }

  function importEnum(v, names, what) {
    if (typeof v === 'number' && Number.isInteger(v) && v >= 0 && v < names.length) {
      return names[v === 0 ? 1 : v];
    }
    if (typeof v === 'string' && names.includes(v)) return v === names[0] ? names[1] : v;
    throw new Error(`${what} must be one of ${names.join(', ')} (got ${JSON.stringify(v)})`);
  }

  // A ComputeStrategyRequest (or PlanCaptureRequest, for several pursuers) in proto3 JSON.
  function importScenario(text) {
    let obj;
    try {
      obj = JSON.parse(text);
    } catch (e) {
      throw new Error(`not valid JSON: ${e.message}`);
    }
    if (obj === null || typeof obj !== 'object' || Array.isArray(obj)) {
      throw new Error('the JSON must be an object (a ComputeStrategyRequest)');
    }
    const o = {};
    for (const [k, v] of Object.entries(obj)) {
      if (!IMPORT_FIELDS[k]) {
        throw new Error(`unknown field "${k}"; a ComputeStrategyRequest has pursuer, ` +
          'evaders, u_min, u_max, algorithm, pursuit, delta, seed, seq_grec_max_passes');
      }
      o[IMPORT_FIELDS[k]] = v;
    }
    let pursuers;
    if (o.pursuers !== undefined) {
      if (!Array.isArray(o.pursuers) || o.pursuers.length === 0) {
        throw new Error('pursuers must be a non-empty array');
      }
      pursuers = o.pursuers.map((p, i) => importPoint(p, `pursuers[${i}]`));
    } else {
      pursuers = [importPoint(o.pursuer ?? { x: 0, y: 0 }, 'pursuer')];
    }
    const evaders = o.evaders ?? [];
    if (!Array.isArray(evaders)) throw new Error('evaders must be an array');
    const next = {
      pursuers,
      evaders: evaders.map((p, i) => importPoint(p, `evaders[${i}]`)),
      u_min: o.u_min === undefined ? '' : importNumber(o.u_min, 'u_min'),
      u_max: o.u_max === undefined ? '' : importNumber(o.u_max, 'u_max'),
      algorithm: importEnum(o.algorithm ?? 1, ALGORITHMS, 'algorithm'),
      pursuit: importEnum(o.pursuit ?? 1, PURSUITS, 'pursuit'),
      delta: o.delta === undefined || o.delta === 0 ? '' : importNumber(o.delta, 'delta'),
      seed: o.seed === undefined ? '' : String(o.seed),
      extra: {},
    };
    if (next.seed !== '' && !/^\d+$/.test(next.seed)) {
      throw new Error(`seed must be a non-negative integer (got ${JSON.stringify(o.seed)})`);
    }
    if (o.seq_grec_max_passes !== undefined) {
      next.extra.seq_grec_max_passes = importNumber(o.seq_grec_max_passes,
        'seq_grec_max_passes');
    }
    if (o.method !== undefined) next.method = String(o.method);
    applyScenario(next);
  }

  function applyScenario(s) {
    state.pursuers = s.pursuers.map((p) => ({ ...p }));
    state.evaders = s.evaders.map((p) => ({ ...p }));
    state.extra = s.extra || {};
    $('u_min').value = s.u_min;
    $('u_max').value = s.u_max;
    $('algorithm').value = s.algorithm;
    $('pursuit').value = s.pursuit;
    $('seed').value = s.seed ?? '';
    $('delta').value = s.delta ?? '';
    if (s.method && [...$('method').options].some((o) => o.value === s.method)) {
      $('method').value = s.method;
    }
    state.selected = null;
    state.results = [];
    state.stale = false;
    state.view = null;
    scenarioChanged(true);
  }

  function exportText() {
    return `${JSON.stringify(strategyRequest($('algorithm').value), null, 2)}\n`;
  }

  function refreshExportNote() {
    const extra = state.pursuers.length - 1;
    $('json-note').textContent = extra > 0
      ? `Export holds P1 only (a ComputeStrategyRequest has one pursuer); ${extra} more ` +
        'pursuer(s) take part in planning. Import also takes a "pursuers" array.'
      : '';
  }

  // ---------------------------------------------------------------- editing

  function scenarioChanged(structural) {
    if (structural) state.stale = state.results.length > 0;
    if (state.plan) state.planChanged = true;
    if ($('bound-follow').checked) $('bound-n').value = String(state.evaders.length);
    refreshExportNote();
    renderAll();
    if ($('auto-solve').checked) scheduleSolve(structural ? 0 : 60);
  }

  function addPoint(kind, p) {
    const list = kind === 'pursuer' ? state.pursuers : state.evaders;
    list.push({ x: round2(p.x), y: round2(p.y) });
    state.selected = { kind, index: list.length - 1 };
    scenarioChanged(true);
  }

  function deletePoint(kind, index) {
    const list = kind === 'pursuer' ? state.pursuers : state.evaders;
    if (kind === 'pursuer' && list.length <= 1) return;  // /v1/strategy needs one
    list.splice(index, 1);
    state.selected = null;
    clearErrors('strategy');
    clearErrors('compare');
    scenarioChanged(true);
  }

  function renderPoints() {
    const body = $('points');
    body.replaceChildren();
    const rows = [
      ...state.pursuers.map((p, i) => ({ kind: 'pursuer', i, p, key: `pursuers[${i}]` })),
      ...state.evaders.map((p, i) => ({ kind: 'evader', i, p, key: `evaders[${i}]` })),
    ];
    for (const r of rows) {
      const selected = state.selected && state.selected.kind === r.kind &&
        state.selected.index === r.i;
      const msgs = messagesFor(r.key);
      const label = r.kind === 'pursuer' ? `P${r.i + 1}` : `E${r.i + 1}`;
      const coord = (axis) => {
        const input = html('input', {
          type: 'number', step: 'any', value: r.p[axis],
          'aria-label': `${label} ${axis}`, 'data-kind': r.kind, 'data-index': r.i,
          'data-axis': axis,
        });
        input.addEventListener('change', () => {
          const v = Number(input.value);
          if (input.value.trim() === '' || !Number.isFinite(v)) return;
          (r.kind === 'pursuer' ? state.pursuers : state.evaders)[r.i][axis] = v;
          state.view = null;
          scenarioChanged(false);
        });
        return html('td', {}, input);
      };
      const del = html('button', {
        type: 'button', text: '×', title: `delete ${label}`, 'aria-label': `delete ${label}`,
        disabled: r.kind === 'pursuer' && state.pursuers.length <= 1,
      });
      del.addEventListener('click', () => deletePoint(r.kind, r.i));
      const tr = html('tr', {
        class: [selected ? 'selected' : '', msgs.length ? 'invalid' : ''].join(' ').trim(),
        'data-row': r.key,
      }, html('td', { class: r.kind === 'pursuer' ? 'tag-p' : 'tag-e', text: label }),
      coord('x'), coord('y'), html('td', {}, del));
      tr.addEventListener('pointerdown', (ev) => {
        if (ev.target.tagName === 'BUTTON') return;
        state.selected = { kind: r.kind, index: r.i };
        drawMain();
        for (const other of body.querySelectorAll('tr.selected')) other.classList.remove('selected');
        tr.classList.add('selected');
      });
      body.append(tr);
      if (msgs.length) {
        body.append(html('tr', { class: 'row-error' },
          html('td', { colspan: 4, text: msgs.join('\n') })));
      }
    }
  }

  // ---------------------------------------------------------------- the plane

  const PLANE = { W: 800, H: 540, L: 58, R: 14, T: 14, B: 40 };

  function useSymlog(values, c) {
    const mode = $('scale').value;
    if (mode !== 'auto') return mode === 'symlog';
    return values.some((v) => Math.abs(v) > SYMLOG_AUTO_RATIO * c);
  }

  // World <-> SVG coordinates for the points `pts`; equal x/y scales unless that would
  // squash an axis below a quarter of its room (as render), the frame filling the plot.
  function makeView(pts, c, logY) {
    const ty = (y) => (logY ? symlog(y, c) : y);
    let xlo = Infinity; let xhi = -Infinity; let ylo = Infinity; let yhi = -Infinity;
    for (const p of pts) {
      xlo = Math.min(xlo, p.x); xhi = Math.max(xhi, p.x);
      ylo = Math.min(ylo, ty(p.y)); yhi = Math.max(yhi, ty(p.y));
    }
    if (!Number.isFinite(xlo)) { xlo = -5; xhi = 5; ylo = ty(-5); yhi = ty(5); }
    const minX = 6; const minY = logY ? 0.5 : 6;
    const widen = (lo, hi, min) => {
      const mid = (lo + hi) / 2; const half = Math.max((hi - lo) / 2, min / 2);
      return [mid - half * 1.1, mid + half * 1.1];
    };
    [xlo, xhi] = widen(xlo, xhi, minX);
    [ylo, yhi] = widen(ylo, yhi, minY);
    const pw = PLANE.W - PLANE.L - PLANE.R; const ph = PLANE.H - PLANE.T - PLANE.B;
    let sx = pw / (xhi - xlo); let sy = ph / (yhi - ylo);
    const s = Math.min(sx, sy);
    const equal = !logY && (xhi - xlo) * s >= 0.25 * pw && (yhi - ylo) * s >= 0.25 * ph;
    if (equal) {
      sx = s; sy = s;
      const xm = (xlo + xhi) / 2; const ym = (ylo + yhi) / 2;
      xlo = xm - pw / s / 2; xhi = xm + pw / s / 2;
      ylo = ym - ph / s / 2; yhi = ym + ph / s / 2;
    }
    return {
      c, logY, equal, xlo, xhi, ylo, yhi,
      X: (x) => PLANE.L + (x - xlo) * sx,
      Y: (y) => PLANE.T + (yhi - ty(y)) * sy,
      invX: (px) => xlo + (px - PLANE.L) / sx,
      invY: (py) => {
        const t = yhi - (py - PLANE.T) / sy;
        return logY ? symexp(t, c) : t;
      },
    };
  }

  function boundsPoints(extraIntercepts) {
    const pts = [...state.pursuers, ...state.evaders];
    for (const list of extraIntercepts) for (const c of list) pts.push(c.point || { x: 0, y: 0 });
    return pts;
  }

  function drawAxes(g, v) {
    const x0 = PLANE.L; const x1 = PLANE.W - PLANE.R;
    const y0 = PLANE.T; const y1 = PLANE.H - PLANE.B;
    const grid = svg('g', { class: 'grid' });
    const labels = svg('g', {});
    for (const x of niceTicks(v.xlo, v.xhi, 8)) {
      const px = v.X(x);
      if (px < x0 - 0.5 || px > x1 + 0.5) continue;
      grid.append(svg('line', { x1: px, y1: y0, x2: px, y2: y1 }));
      labels.append(svg('text', { x: px, y: y1 + 16, 'text-anchor': 'middle',
        class: 'tick-label' }, compact(x)));
    }
    const yt = (v.logY ? symlogTicks(v.ylo, v.yhi, v.c) : niceTicks(v.ylo, v.yhi, 7))
      .filter((y) => v.Y(y) >= y0 - 0.5 && v.Y(y) <= y1 + 0.5);
    for (const y of spacedTicks(yt, v.Y, 14)) {
      const py = v.Y(y);
      grid.append(svg('line', { x1: x0, y1: py, x2: x1, y2: py }));
      labels.append(svg('text', { x: x0 - 6, y: py + 4, 'text-anchor': 'end',
        class: 'tick-label' }, compact(y)));
    }
    g.append(grid);
    g.append(svg('rect', { x: x0, y: y0, width: x1 - x0, height: y1 - y0, class: 'axis-frame' }));
    g.append(labels);
    g.append(svg('text', { x: (x0 + x1) / 2, y: PLANE.H - 6, 'text-anchor': 'middle',
      class: 'axis-title' }, 'x'));
    g.append(svg('text', { x: 14, y: (y0 + y1) / 2, 'text-anchor': 'middle',
      class: 'axis-title' }, 'y'));  // the legend names the scale
  }

  // One pursuer's route: path from `start` through the intercepts (X leg, then Y leg, for
  // Manhattan), the evaders' tracks and the numbered intercept markers.
  function drawRoute(g, v, route, opts) {
    const { start, intercepts, color, role, stale } = route;
    const layer = svg('g', { class: stale ? 'stale-result' : '' });
    if (!stale) {
      intercepts.forEach((c, k) => {
        // A plan's `order` names the evaders (indices into the request) in capture order.
        const e = state.evaders[route.order ? route.order[k] : c.evader_index];
        if (!e) return;
        layer.append(svg('line', { class: 'track', x1: v.X(e.x), y1: v.Y(e.y),
          x2: v.X(c.point.x), y2: v.Y(c.point.y) }));
      });
    }
    let px = start.x; let py = start.y;
    const pts = [`${v.X(px)},${v.Y(py)}`];
    for (const c of intercepts) {
      if (!opts.euclidean) pts.push(`${v.X(c.point.x)},${v.Y(py)}`);
      px = c.point.x; py = c.point.y;
      pts.push(`${v.X(px)},${v.Y(py)}`);
    }
    layer.append(svg('polyline', { class: 'path', points: pts.join(' '), stroke: color }));
    intercepts.forEach((c, k) => {
      const cls = speedClass(c.speed, opts.uMin, opts.uMax);
      const cx = v.X(c.point.x); const cy = v.Y(c.point.y);
      const marker = svg('circle', {
        class: `intercept ${cls}`, cx, cy, r: 6,
        'data-role': stale ? undefined : role, 'data-order': k + 1,
        'data-evader': c.evader_index, 'data-time': c.time,
        stroke: opts.ring ? color : undefined, 'stroke-width': opts.ring ? 2.5 : undefined,
      });
      svgTitle(marker, `capture ${k + 1}: E${c.evader_index + 1} at t = ${fmt(c.time, 8)}, ` +
        `speed ${fmt(c.speed)}, (${fmt(c.point.x)}, ${fmt(c.point.y)}), ` +
        `${c.above ? 'from below' : 'from above'}`);
      layer.append(marker);
      if (!stale) {
        layer.append(svg('text', { class: 'intercept-label', x: cx + 8, y: cy - 7 },
          String(k + 1)));
      }
    });
    g.append(layer);
  }

  function drawStarts(g, v, editable) {
    state.evaders.forEach((e, i) => {
      const sel = state.selected && state.selected.kind === 'evader' && state.selected.index === i;
      const h = svg('g', { class: `handle${sel ? ' selected' : ''}`, 'data-kind': 'evader',
        'data-index': i, 'data-role': 'evader' });
      h.append(svg('circle', { class: 'evader-start', cx: v.X(e.x), cy: v.Y(e.y), r: 6.5 }));
      svgTitle(h, `E${i + 1} starts at (${fmt(e.x)}, ${fmt(e.y)})` +
        (editable ? ': drag to move, Delete to remove' : ''));
      h.append(svg('text', { class: 'point-label', x: v.X(e.x) + 9, y: v.Y(e.y) + 4 },
        `E${i + 1}`));
      g.append(h);
    });
    state.pursuers.forEach((p, i) => {
      const sel = state.selected && state.selected.kind === 'pursuer' && state.selected.index === i;
      const h = svg('g', { class: `handle${sel ? ' selected' : ''}`, 'data-kind': 'pursuer',
        'data-index': i, 'data-role': 'pursuer' });
      h.append(svg('rect', { class: 'pursuer-start', x: v.X(p.x) - 6.5, y: v.Y(p.y) - 6.5,
        width: 13, height: 13, fill: PALETTE[i % PALETTE.length] }));
      svgTitle(h, `P${i + 1} starts at (${fmt(p.x)}, ${fmt(p.y)})`);
      h.append(svg('text', { class: 'point-label', x: v.X(p.x) + 10, y: v.Y(p.y) + 15 },
        `P${i + 1}`));
      g.append(h);
    });
  }

  function currentView() {
    if (state.view) return state.view;
    const primary = state.results[0];
    const intercepts = primary ? [primary.response.intercepts] : [];
    const c = linearThreshold();
    const ys = intercepts.flat().map((i) => i.point.y);
    return makeView(boundsPoints(intercepts), c, useSymlog(ys, c));
  }

  function drawMain() {
    const plane = $('plane');
    const v = currentView();
    plane.replaceChildren();
    const g = svg('g', {});
    drawAxes(g, v);
    const primary = state.results[0];
    if (primary) {
      drawRoute(g, v, {
        start: primary.request.pursuer, intercepts: primary.response.intercepts,
        color: PALETTE[0], role: 'intercept', stale: state.stale,
      }, {
        euclidean: primary.response.pursuit === 'PURSUIT_EUCLIDEAN',
        uMin: primary.request.u_min, uMax: primary.request.u_max,
      });
    }
    drawStarts(g, v, true);
    if (state.evaders.length === 0) {
      g.append(svg('text', { class: 'empty-note', x: PLANE.W / 2, y: PLANE.T + 30,
        'text-anchor': 'middle' }, 'Click to place an evader'));
    }
    plane.append(g);
    $('legend-path').textContent = $('pursuit').value === 'PURSUIT_EUCLIDEAN'
      ? 'pursuer path (straight)' : 'pursuer path (X, then Y)';
    $('legend-scale').textContent = v.logY
      ? `y: symlog, linear to ±${fmt(v.c, 3)}`
      : (v.equal ? '' : 'x and y scaled separately');
    return v;
  }

  function svgPoint(ev) {
    const plane = $('plane');
    const m = plane.getScreenCTM();
    if (!m) return { x: 0, y: 0 };
    const p = new DOMPoint(ev.clientX, ev.clientY).matrixTransform(m.inverse());
    return { x: p.x, y: p.y };
  }

  function insidePlot(p) {
    return p.x >= PLANE.L && p.x <= PLANE.W - PLANE.R && p.y >= PLANE.T &&
      p.y <= PLANE.H - PLANE.B;
  }

  function setupPlaneEditing() {
    const plane = $('plane');
    plane.addEventListener('pointerdown', (ev) => {
      if (ev.button !== 0) return;
      const handle = ev.target.closest('.handle');
      const p = svgPoint(ev);
      if (handle) {
        const kind = handle.getAttribute('data-kind');
        const index = Number(handle.getAttribute('data-index'));
        state.selected = { kind, index };
        state.view = currentView();  // frozen until the drag ends
        state.drag = { kind, index, moved: false, start: p, pointerId: ev.pointerId };
        plane.setPointerCapture(ev.pointerId);
        renderPoints();
        drawMain();
        ev.preventDefault();
        return;
      }
      state.press = insidePlot(p) ? { start: p, pointerId: ev.pointerId } : null;
    });
    plane.addEventListener('pointermove', (ev) => {
      const d = state.drag;
      if (!d || d.pointerId !== ev.pointerId) return;
      const p = svgPoint(ev);
      if (!d.moved && Math.hypot(p.x - d.start.x, p.y - d.start.y) < 3) return;
      d.moved = true;
      const v = state.view;
      const list = d.kind === 'pursuer' ? state.pursuers : state.evaders;
      const cx = Math.min(Math.max(p.x, PLANE.L), PLANE.W - PLANE.R);
      const cy = Math.min(Math.max(p.y, PLANE.T), PLANE.H - PLANE.B);
      list[d.index] = { x: round2(v.invX(cx)), y: round2(v.invY(cy)) };
      scenarioChanged(false);
    });
    const end = (ev) => {
      const d = state.drag;
      if (d && d.pointerId === ev.pointerId) {
        state.drag = null;
        state.view = null;
        if (d.moved) scenarioChanged(false); else drawMain();
        return;
      }
      const press = state.press;
      state.press = null;
      if (!press || press.pointerId !== ev.pointerId || ev.type !== 'pointerup') return;
      const p = svgPoint(ev);
      if (Math.hypot(p.x - press.start.x, p.y - press.start.y) > 4) return;
      const v = currentView();
      const tool = document.querySelector('input[name="tool"]:checked').value;
      addPoint(tool, { x: v.invX(p.x), y: v.invY(p.y) });
    };
    plane.addEventListener('pointerup', end);
    plane.addEventListener('pointercancel', end);
    document.addEventListener('keydown', (ev) => {
      const t = ev.target;
      if (t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT')) {
        return;
      }
      if ((ev.key === 'Delete' || ev.key === 'Backspace') && state.selected) {
        deletePoint(state.selected.kind, state.selected.index);
        ev.preventDefault();
      } else if (ev.key === 'Escape' && state.selected) {
        state.selected = null;
        renderAll();
      }
    });
  }

  // ---------------------------------------------------------------- time axis and tables

  function drawTimeline() {
    const el = $('timeline');
    el.replaceChildren();
    const rows = state.stale ? [] : state.results;
    const W = 800; const L = 118; const R = 70; const top = 22; const rowH = 40;
    const H = top + Math.max(1, rows.length) * rowH + 30;
    el.setAttribute('viewBox', `0 0 ${W} ${H}`);
    if (rows.length === 0) {
      el.append(svg('text', { class: 'empty-note', x: W / 2, y: top + 14,
        'text-anchor': 'middle' }, state.stale ? 'Solve to see the capture times' : 'No result yet'));
      return;
    }
    const tmax = Math.max(...rows.map((r) => r.response.total_time), 1e-12);
    const c = linearThreshold();
    const logT = useSymlog([tmax], c);
    const tt = (t) => (logT ? symlog(t, c) : t);
    const X = (t) => L + (tt(t) / tt(tmax)) * (W - L - R);
    const axisY = top + rows.length * rowH + 2;
    const g = svg('g', {});
    const ticks = (logT ? symlogTicks(0, tt(tmax), c) : niceTicks(0, tmax, 8))
      .filter((t) => t >= 0 && t <= tmax * (1 + 1e-9));
    for (const t of spacedTicks(ticks, X, 44)) {
      g.append(svg('line', { class: 'timeline-axis', x1: X(t), y1: axisY, x2: X(t), y2: axisY + 5 }));
      g.append(svg('text', { class: 'tick-label', x: X(t), y: axisY + 17, 'text-anchor': 'middle' },
        compact(t)));
    }
    g.append(svg('line', { class: 'timeline-axis', x1: L, y1: axisY, x2: W - R, y2: axisY }));
    g.append(svg('text', { class: 'axis-title', x: W - R + 6, y: axisY + 4 },
      logT ? 't (symlog)' : 't'));
    rows.forEach((r, i) => {
      const y = top + i * rowH + rowH / 2;
      g.append(svg('text', { class: 'row-label', x: 8, y: y + 4 }, shortName(r.algorithm)));
      g.append(svg('line', { class: 'timeline-bar', x1: X(0), y1: y, x2: X(r.response.total_time), y2: y }));
      let lastX = -Infinity; let below = false;
      r.response.intercepts.forEach((ic, k) => {
        const m = svg('circle', { class: `intercept ${speedClass(ic.speed, r.request.u_min, r.request.u_max)}`,
          cx: X(ic.time), cy: y, r: 5.5 });
        svgTitle(m, `capture ${k + 1}: E${ic.evader_index + 1} at t = ${fmt(ic.time, 8)}`);
        g.append(m);
        below = X(ic.time) - lastX < 14 ? !below : false;  // crowded: alternate sides
        lastX = X(ic.time);
        g.append(svg('text', { class: 'intercept-label', x: X(ic.time), y: below ? y + 18 : y - 9,
          'text-anchor': 'middle' }, String(k + 1)));
      });
      g.append(svg('text', { class: 'tick-label', x: X(r.response.total_time) + 10, y: y + 4 },
        compact(r.response.total_time)));
    });
    el.append(g);
  }

  function scheduleTable(r) {
    const resp = r.response;
    const meta = [
      resp.proven_optimal ? 'proven optimal' : 'not proven optimal',
      `pursuit ${shortName(resp.pursuit)}`,
      `${fmt(resp.compute_seconds * 1000, 3)} ms`,
    ];
    if (resp.passes) meta.push(`${resp.passes} passes`);
    if (resp.samples && resp.samples !== '0') meta.push(`${resp.samples} samples`);
    if (resp.frontier_max) meta.push(`frontier ≤ ${resp.frontier_max}`);
    const body = html('tbody');
    resp.intercepts.forEach((c, k) => {
      const cls = speedClass(c.speed, r.request.u_min, r.request.u_max);
      body.append(html('tr', {},
        html('td', { text: String(k + 1) }),
        html('td', {}, html('span', { class: `swatch ${cls}` }), `E${c.evader_index + 1}`),
        html('td', { text: fmt(c.speed) }),
        html('td', { text: fmt(c.stage_time) }),
        html('td', { text: fmt(c.time) }),
        html('td', { text: `(${fmt(c.point.x, 4)}, ${fmt(c.point.y, 4)})` })));
    });
    const table = html('table', { class: 'schedule' },
      html('thead', {}, html('tr', {}, ...['#', 'evader', 'speed', 'stage time',
        'capture time', 'intercept'].map((t) => html('th', { text: t })))),
      body,
      html('tfoot', {}, html('tr', {}, html('td', { text: 'total', colspan: 4 }),
        html('td', { text: fmt(resp.total_time, 10), 'data-role': 'table-total' }),
        html('td', {}))));
    const note = resp.optimality_note ? html('p', { class: 'meta', text: resp.optimality_note }) : null;
    return html('div', { class: 'result' },
      html('h4', { text: shortName(resp.algorithm_used || r.algorithm) }),
      html('p', { class: 'meta', text: meta.join(' · ') }), note, table);
  }

  function renderResults() {
    const total = $('total-time');
    const primary = state.results[0];
    total.textContent = primary ? fmt(primary.response.total_time, 10) : '–';
    total.classList.toggle('stale', state.stale || state.solveCtl !== null);
    $('optimal').hidden = !(primary && primary.response.proven_optimal && !state.stale);
    const tables = $('tables');
    tables.replaceChildren();
    const summary = $('compare-summary');
    summary.hidden = true;
    if (state.stale) return;
    for (const r of state.results) tables.append(scheduleTable(r));
    if (state.results.length === 2) {
      const [a, b] = state.results;
      const ratio = a.response.total_time / b.response.total_time;
      const pct = (ratio - 1) * 100;
      summary.replaceChildren(
        `${shortName(a.algorithm)} ${fmt(a.response.total_time, 8)} / ` +
        `${shortName(b.algorithm)} ${fmt(b.response.total_time, 8)} = `,
        html('strong', { 'data-role': 'ratio', text: fmt(ratio, 6) }),
        ` (${shortName(a.algorithm)} is ${fmt(Math.abs(pct), 3)}% ` +
        `${pct >= 0 ? 'longer' : 'shorter'})`);
      summary.hidden = false;
    }
  }

  function renderAll() {
    renderPoints();
    drawMain();
    drawTimeline();
    renderResults();
    renderPlanState();
    renderErrors();
    const n = state.evaders.length;
    $('bound-area').placeholder = `auto: ${fmt(autoArea(), 4)}`;
    $('bound-n').placeholder = String(n);
  }

  // ---------------------------------------------------------------- solve

  function scheduleSolve(delay) {
    clearTimeout(state.solveTimer);
    state.solveTimer = setTimeout(solve, delay);
  }

  async function solve() {
    clearTimeout(state.solveTimer);
    const seq = ++state.solveSeq;
    if (state.solveCtl) state.solveCtl.abort();
    const ctl = new AbortController();
    state.solveCtl = ctl;
    $('busy').hidden = false;
    const algorithms = [$('algorithm').value];
    const cmp = $('compare').value;
    if (cmp && cmp !== algorithms[0]) algorithms.push(cmp);
    const requests = algorithms.map((a) => strategyRequest(a));
    const settled = await Promise.allSettled(
      requests.map((r) => callApi('/v1/strategy', r, ctl.signal)));
    if (seq !== state.solveSeq) return;  // a newer solve owns the page
    state.solveCtl = null;
    $('busy').hidden = true;
    clearErrors('strategy');
    clearErrors('compare');
    const results = [];
    settled.forEach((s, i) => {
      const source = i === 0 ? 'strategy' : 'compare';
      if (s.status === 'fulfilled') {
        results.push({ algorithm: algorithms[i], request: requests[i], response: s.value });
      } else if (!(s.reason && s.reason.name === 'AbortError') &&
                 (i === 0 || settled[0].status === 'fulfilled')) {  // one message suffices
        setError(source, s.reason instanceof ApiError ? s.reason
          : new ApiError(0, 'INTERNAL', String(s.reason)));
      }
    });
    // A failed primary leaves nothing to compare against.
    state.results = settled[0].status === 'fulfilled' ? results : [];
    state.stale = false;
    if (!state.drag) state.view = null;
    renderAll();
    scheduleBound();
  }

  // ---------------------------------------------------------------- plan

  function renderPlanState() {
    const status = $('plan-status');
    if (state.plan && state.planChanged && !status.classList.contains('unavailable')) {
      status.textContent = 'The scenario changed since this plan: plan again to update it.';
    }
  }

  async function plan() {
    const status = $('plan-status');
    const planeEl = $('plan-plane');
    clearErrors('plan');
    status.className = 'status';
    status.textContent = 'planning…';
    const request = planRequest();
    let response;
    try {
      response = await callApi('/v1/plan', request);
    } catch (e) {
      state.plan = null;
      planeEl.setAttribute('hidden', '');  // an SVG element has no .hidden
      $('plan-table').replaceChildren();
      $('makespan').textContent = '–';
      if (e instanceof ApiError && (e.status === 404 || e.status === 501)) {
        status.className = 'status unavailable';
        status.setAttribute('data-state', 'unavailable');
        status.textContent = 'Planning is not available on this server: POST /v1/plan ' +
          `answered ${e.status} (${e.code}). It needs an evasion-server with PlanCapture.`;
      } else {
        status.className = 'status error';
        status.setAttribute('data-state', 'error');
        status.textContent = e.message;
        setError('plan', e instanceof ApiError ? e : new ApiError(0, 'INTERNAL', String(e)));
      }
      renderErrors();
      return;
    }
    state.plan = { request, response };
    state.planChanged = false;
    status.setAttribute('data-state', 'planned');
    drawPlan();
    renderErrors();
  }

  function drawPlan() {
    const { request, response } = state.plan;
    const status = $('plan-status');
    const planeEl = $('plan-plane');
    const plans = Array.isArray(response.plans) ? response.plans : [];
    const all = plans.map((p) => p.intercepts || []);
    const c = linearThreshold();
    const v = makeView(boundsPoints(all), c, useSymlog(all.flat().map((i) => i.point.y), c));
    planeEl.replaceChildren();
    const g = svg('g', {});
    drawAxes(g, v);
    for (const p of plans) {
      const idx = p.pursuer_index ?? 0;
      drawRoute(g, v, {
        start: request.pursuers[idx] || { x: 0, y: 0 }, intercepts: p.intercepts || [],
        order: (p.order || []).length === (p.intercepts || []).length ? p.order : null,
        color: PALETTE[idx % PALETTE.length], role: 'plan-intercept', stale: false,
      }, {
        euclidean: request.pursuit === 'PURSUIT_EUCLIDEAN', uMin: request.u_min,
        uMax: request.u_max, ring: true,
      });
    }
    drawStarts(g, v, false);
    planeEl.append(g);
    planeEl.removeAttribute('hidden');
    $('makespan').textContent = fmt(response.makespan, 10);
    status.className = 'status';
    const lb = response.lower_bound ? `, lower bound ${fmt(response.lower_bound, 8)}` : '';
    status.textContent = `${shortName(response.method_used || 'PLAN_METHOD_UNSPECIFIED')}: ` +
      `makespan ${fmt(response.makespan, 10)}` +
      `${response.proven_optimal ? ' (proven optimal)' : ''}${lb}; ` +
      `${fmt((response.compute_seconds || 0) * 1000, 3)} ms`;
    const body = html('tbody');
    for (const p of plans) {
      const idx = p.pursuer_index ?? 0;
      body.append(html('tr', {},
        html('td', {}, html('span', { class: 'swatch', 'data-pursuer': idx }), `P${idx + 1}`),
        html('td', { text: (p.order || []).map((e) => `E${e + 1}`).join(' → ') || '(none)' }),
        html('td', { text: fmt(p.total_time || 0, 8) })));
    }
    const table = html('table', { class: 'schedule' },
      html('thead', {}, html('tr', {}, ...['pursuer', 'capture order', 'time']
        .map((t) => html('th', { text: t })))), body);
    $('plan-table').replaceChildren(table);
    // Swatch colours are data, not style: set them through the CSSOM (allowed by the CSP).
    for (const s of table.querySelectorAll('.swatch[data-pursuer]')) {
      s.style.background = PALETTE[Number(s.getAttribute('data-pursuer')) % PALETTE.length];
    }
  }

  // ---------------------------------------------------------------- bound

  function autoArea() {
    if (state.evaders.length < 2) return 1;
    const xs = state.evaders.map((e) => e.x); const ys = state.evaders.map((e) => e.y);
    const a = (Math.max(...xs) - Math.min(...xs)) * (Math.max(...ys) - Math.min(...ys));
    return a > 0 ? round2(a) : 1;
  }

  function boundRequest() {
    const n = numberValue('bound-n');
    const area = numberValue('bound-area');
    const r = {
      n: n === undefined ? state.evaders.length : n,
      u_min: numberValue('u_min'),
      u_max: numberValue('u_max'),
      area: area === undefined ? autoArea() : area,
      delta_x: numberValue('bound-dx') ?? 0,
      delta_y: numberValue('bound-dy') ?? 0,
    };
    r.include_curve = Number.isFinite(r.n) && r.n <= BOUND_CURVE_MAX_N;
    for (const k of Object.keys(r)) if (r[k] === undefined) delete r[k];
    return r;
  }

  function scheduleBound(force) {
    if (!force && !$('bound-follow').checked) return;
    const key = JSON.stringify(boundRequest());
    if (!force && key === state.lastBoundKey) return;
    clearTimeout(state.boundTimer);
    state.boundTimer = setTimeout(bound, force ? 0 : 120);
  }

  async function bound() {
    const seq = ++state.boundSeq;
    const request = boundRequest();
    state.lastBoundKey = JSON.stringify(request);
    let response;
    try {
      response = await callApi('/v1/upper-bound', request);
    } catch (e) {
      if (seq !== state.boundSeq) return;
      clearErrors('bound');
      setError('bound', e instanceof ApiError ? e : new ApiError(0, 'INTERNAL', String(e)));
      $('bound-plot').replaceChildren();
      $('bound-plot').setAttribute('hidden', '');
      $('bound-summary').textContent = `No bound: ${e.message}`;
      $('bound-summary').className = 'status error';
      $('bound-readout').textContent = '';
      renderErrors();
      return;
    }
    if (seq !== state.boundSeq) return;
    clearErrors('bound');
    drawBound(request, response);
    renderErrors();
  }

  function drawBound(request, r) {
    const el = $('bound-plot');
    el.replaceChildren();
    el.removeAttribute('hidden');
    const W = 800; const H = 320; const L = 64; const R = 20; const top = 26; const B = 42;
    const curve = Array.isArray(r.curve) ? r.curve : [];
    const n = request.n;
    const parts = [r.at_star, r.at_argmax].filter(Boolean);
    const all = [...curve, ...parts];
    const ymax = Math.max(...all.map((p) => p.total || 0), 1e-12) * 1.08;
    const X = (k) => L + (k / Math.max(n, 1)) * (W - L - R);
    const Y = (t) => top + (1 - t / ymax) * (H - top - B);
    const g = svg('g', {});
    const grid = svg('g', { class: 'grid' });
    for (const t of niceTicks(0, ymax, 6)) {
      grid.append(svg('line', { x1: L, y1: Y(t), x2: W - R, y2: Y(t) }));
      g.append(svg('text', { class: 'tick-label', x: L - 6, y: Y(t) + 4, 'text-anchor': 'end' },
        compact(t)));
    }
    for (const k of niceTicks(0, n, 8)) {
      if (k !== Math.round(k) && n >= 8) continue;
      g.append(svg('text', { class: 'tick-label', x: X(k), y: H - B + 16, 'text-anchor': 'middle' },
        fmt(k, 6)));
    }
    g.prepend(grid);
    g.append(svg('rect', { class: 'axis-frame', x: L, y: top, width: W - L - R, height: H - top - B }));
    g.append(svg('text', { class: 'axis-title', x: (L + W - R) / 2, y: H - 6,
      'text-anchor': 'middle' }, 'n_max (evaders at u_max)'));
    g.append(svg('text', { class: 'axis-title', x: 14, y: top - 10 }, 'T'));
    if (curve.length > 0) {
      const line = (f) => curve.map((p) => `${X(p.n_max || 0)},${Y(f(p))}`).join(' ');
      g.append(svg('polyline', { class: 'curve-part part-fast', points: line((p) => p.t_nmax || 0) }));
      g.append(svg('polyline', { class: 'curve-part part-transition',
        points: line((p) => p.t_transition || 0) }));
      g.append(svg('polyline', { class: 'curve-part part-slow', points: line((p) => p.t_nmin || 0) }));
      g.append(svg('polyline', { class: 'curve', 'data-role': 'bound-curve',
        points: line((p) => p.total || 0) }));
    } else {
      g.append(svg('text', { class: 'empty-note', x: (L + W) / 2, y: top + 24,
        'text-anchor': 'middle' }, `curve left out for n > ${BOUND_CURVE_MAX_N}`));
    }
    const mark = (k, t, cls, label, above) => {
      g.append(svg('line', { class: `marker-${cls}`, x1: X(k), y1: top, x2: X(k), y2: H - B }));
      g.append(svg('circle', { class: `marker-${cls}-dot`, cx: X(k), cy: Y(t), r: 5,
        'data-role': `bound-${cls}` }));
      const right = X(k) < W * 0.7;
      g.append(svg('text', { class: `marker-label ${cls}`, x: X(k) + (right ? 8 : -8),
        y: above ? top + 14 : top + 30, 'text-anchor': right ? 'start' : 'end' }, label));
    };
    const star = r.n_max_star || 0; const argmax = r.n_max_argmax || 0;
    mark(star, r.bound || 0, 'star', `n_max* = ${star}`, true);
    mark(argmax, r.bound_argmax || 0, 'argmax', `argmax = ${argmax}`, star !== argmax);
    el.append(g);
    const gap = r.bound > 0 ? (r.bound_argmax / r.bound - 1) * 100 : 0;
    $('bound-readout').textContent = `T(n_max*) = ${fmt(r.bound || 0, 6)} · max T = ` +
      `${fmt(r.bound_argmax || 0, 6)}`;
    const s = $('bound-summary');
    s.className = 'status';
    s.textContent = `n = ${n}, u = [${fmt(request.u_min)}, ${fmt(request.u_max)}], ` +
      `A = ${fmt(request.area, 6)}, Δx = ${fmt(request.delta_x)}, Δy = ${fmt(request.delta_y)}. ` +
      `The paper's n_max* = ${star} (closed form ${fmt(r.n_max_star_real || 0, 5)}) gives ` +
      `T = ${fmt(r.bound || 0, 6)}; the true argmax n_max = ${argmax} gives ` +
      `T = ${fmt(r.bound_argmax || 0, 6)}` + (gap > 0 ? `, ${fmt(gap, 3)}% more.` : '.') +
      ' Dashed: T_nmax (orange), T_transition (grey), T_nmin (green).';
  }

  // ---------------------------------------------------------------- wiring

  function setImportError(message) {
    clearErrors('import');
    if (message) setError('import', { field: 'import', message });
    renderErrors();
  }
  FIELD_INPUTS.import = 'json';

  function init() {
    setupPlaneEditing();
    $('solve').addEventListener('click', () => solve());
    for (const id of ['u_min', 'u_max', 'algorithm', 'compare', 'pursuit', 'seed', 'delta']) {
      $(id).addEventListener('change', () => {
        if (state.plan) state.planChanged = true;
        renderAll();
        if ($('auto-solve').checked) scheduleSolve(0);
      });
    }
    $('scale').addEventListener('change', () => {
      state.view = null;
      renderAll();
      if (state.plan) drawPlan();
    });
    $('export').addEventListener('click', () => {
      $('json').value = exportText();
      setImportError('');
    });
    $('load-json').addEventListener('click', () => {
      try {
        importScenario($('json').value);
        setImportError('');
      } catch (e) {
        setImportError(e.message);
      }
    });
    $('download').addEventListener('click', () => {
      const blob = new Blob([exportText()], { type: 'application/json' });
      const a = html('a', { href: URL.createObjectURL(blob), download: 'scenario.json' });
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(a.href), 1000);
    });
    $('file').addEventListener('change', async () => {
      const f = $('file').files[0];
      if (!f) return;
      const text = await f.text();
      $('json').value = text;
      try {
        importScenario(text);
        setImportError('');
      } catch (e) {
        setImportError(`${f.name}: ${e.message}`);
      }
      $('file').value = '';
    });
    $('plan').addEventListener('click', () => plan());
    $('bound').addEventListener('click', () => scheduleBound(true));
    for (const id of ['bound-n', 'bound-area', 'bound-dx', 'bound-dy']) {
      $(id).addEventListener('change', () => {
        if (id === 'bound-n') $('bound-follow').checked = false;
        scheduleBound(true);
      });
    }
    $('bound-follow').addEventListener('change', () => {
      if ($('bound-follow').checked) {
        $('bound-n').value = String(state.evaders.length);
        scheduleBound(true);
      }
    });
    $('token').addEventListener('change', () => scheduleSolve(0));

    applyScenario({
      pursuers: [DEFAULT_SCENARIO.pursuer], evaders: DEFAULT_SCENARIO.evaders,
      u_min: DEFAULT_SCENARIO.u_min, u_max: DEFAULT_SCENARIO.u_max,
      algorithm: DEFAULT_SCENARIO.algorithm, pursuit: DEFAULT_SCENARIO.pursuit,
    });
    $('json').value = exportText();
    solve();
  }

  if (document.readyState === 'loading') {
    document.addEventListener('DOMContentLoaded', init);
  } else {
    init();
  }
})();
