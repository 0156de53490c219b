/* The explorer page of one scene (solver/study/explore.py writes it, with MFX_DATA and the Bokeh
 * document). The grid and the plots are Bokeh models found by name; the run data come from
 * runs/<id>.js (MFX.receive), loaded when a cell is selected. */
(function () {
  "use strict";
  const D = window.MFX_DATA;
  const COLOURS = {
    steady: "#4c78a8", periodic: "#54a24b", nonperiodic: "#b279a2", flat: "#e4e4e4",
    growing: "#f58518", undetermined: "#bab0ac",
    stable: "#9ecae9", unstable: "#f58518", neutral: "#c7c7c7",
    divergence: "#8c8c8c", flutter_divergence: "#9467bd", flutter: "#ff9d2e",
    oscillatory_irregular: "#e377c2",
    symmetric: "#72b7b2", asymmetric: "#eeca3b",
    up_down: "#54a24b", one_sided_up: "#4c78a8", one_sided_down: "#9d755d",
    travelling: "#e45756", standing: "#4c78a8", in_phase: "#72b7b2", none: "#e4e4e4",
    ok: "#54a24b", not_converged: "#f4a582", blew_up: "#b2182b", compressed: "#d6604d",
    error: "#444444", missing: "#ffffff", failed: "#b2182b",
  };
  const EXTRA = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
  const ABBR = {
    steady: "steady", periodic: "per", nonperiodic: "nonp", flat: "flat", growing: "grow",
    undetermined: "?", stable: "stab", unstable: "unst", neutral: "neut", divergence: "div",
    flutter_divergence: "f+d", flutter: "flut", oscillatory_irregular: "irr", symmetric: "sym",
    asymmetric: "asym", up_down: "u/d", one_sided_up: "up", one_sided_down: "down",
    travelling: "trav", standing: "stand", in_phase: "inph", none: "none", ok: "ok",
    not_converged: "n.c.", blew_up: "blew", compressed: "comp", error: "err", missing: "",
  };
  const OUTCOME_KEYS_FIRST = ["status", "stop_reason", "t_reached", "stability", "growth_rate",
    "instability", "long_time", "frequency", "period", "symmetry", "sidedness", "waves", "amplitude"];

  const state = { sel: {}, colour: D.default_colour, visible: [], current: null, cache: {},
    body: null, frame: 0, azim: -60, guard: false, decoded: null };
  // the models by name, in the grid's document or the run plots' (embedded after the grid)
  const M = (name) => {
    for (const d of Bokeh.documents) { const m = d.get_model_by_name(name); if (m) return m; }
    return null;
  };
  const $ = (id) => document.getElementById(id);
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" }[c]));
  const R = D.runs;
  const nRuns = R.id.length;

  let extraOf = null; // classes without a fixed colour -> one of EXTRA (computed once)
  function colourOf(v) {
    if (v === null || v === undefined) return "#ffffff";
    if (COLOURS[v]) return COLOURS[v];
    if (extraOf === null) {
      extraOf = {};
      for (const c of D.colour_by) for (const x of R["c_" + c] || []) {
        if (x !== null && !COLOURS[x] && !(x in extraOf)) extraOf[x] = EXTRA[Object.keys(extraOf).length % EXTRA.length];
      }
    }
    return extraOf[v] || "#cccccc";
  }
  function fmt(v) {
    if (typeof v === "number") {
      if (!isFinite(v)) return "";
      if (Number.isInteger(v)) return String(v);
      const a = Math.abs(v);
      return a !== 0 && (a < 1e-3 || a >= 1e5) ? v.toExponential(3) : String(+v.toPrecision(4));
    }
    return String(v);
  }
  function coordText(k, sep) {
    const parts = [];
    for (const d of D.dims) parts.push(d + " = " + D.labels[d][R.coord[d][k]]);
    return parts.join(sep || ", ");
  }

  // ---------- controls ----------
  function buildControls() {
    const box = $("mfx-controls");
    const html = [];
    const dims = [...D.selectors];
    for (const f of D.filters) if (!dims.includes(f)) dims.push(f);
    for (const d of dims) {
      const onGrid = d === D.x || d === D.y;
      const labels = onGrid ? [`all (${d === D.x ? "x" : "y"} axis)`] : D.labels[d] || [];
      const fixed = !D.selectors.includes(d);
      html.push(`<span class="ctl"><label for="mfx-sel-${esc(d)}">${esc(d)}</label><select id="mfx-sel-${esc(d)}" data-dim="${esc(d)}"${fixed ? ` disabled title="${onGrid ? "an axis of the grid" : "fixed by the scene"}"` : ""}>` +
        labels.map((l, i) => `<option value="${i}">${esc(l)}</option>`).join("") +
        (labels.length ? "" : "<option>-</option>") + "</select></span>");
      if (!fixed) state.sel[d] = 0;
    }
    html.push(`<span class="ctl"><label for="mfx-colour">colour by</label><select id="mfx-colour">` +
      D.colour_by.map((c) => `<option${c === state.colour ? " selected" : ""}>${esc(c)}</option>`).join("") +
      "</select></span>");
    box.innerHTML = html.join("");
    for (const el of box.querySelectorAll("select[data-dim]")) {
      el.addEventListener("change", () => { state.sel[el.dataset.dim] = +el.value; renderGrid(); });
    }
    $("mfx-colour").addEventListener("change", (e) => { state.colour = e.target.value; renderGrid(); });
    $("mfx-slider").addEventListener("input", (e) => { state.frame = +e.target.value; drawFrame(); });
    $("mfx-azim").addEventListener("input", (e) => { state.azim = +e.target.value; drawFrame(true); });
  }

  function uniqueFactors(labels) {
    const seen = {};
    return labels.map((l) => { seen[l] = (seen[l] || 0) + 1; return seen[l] > 1 ? l + " (" + seen[l] + ")" : l; });
  }

  // ---------- the grid ----------
  function renderGrid() {
    const xs = D.x ? uniqueFactors(D.labels[D.x]) : ["-"];
    const ys = D.y ? uniqueFactors(D.labels[D.y]) : ["-"];
    const vis = [];
    for (let k = 0; k < nRuns; k++) {
      let ok = true;
      for (const d of D.selectors) if (R.coord[d][k] !== state.sel[d]) { ok = false; break; }
      if (ok) vis.push(k);
    }
    state.visible = vis;
    const col = R["c_" + state.colour] || [];
    const small = xs.length <= 14 && ys.length <= 16;
    const data = { x: [], y: [], fill: [], text: [], id: [], tip: [], cls: [], status: [] };
    const bad = { x: [], y: [] }, miss = { x: [], y: [] };
    const counts = {};
    let failed = 0, missing = 0;
    for (const k of vis) {
      const st = R.status[k];
      const cls = col[k] === undefined ? null : col[k];
      const isBad = st !== "ok" && st !== "missing";
      const cx = D.x ? xs[R.coord[D.x][k]] : "-", cy = D.y ? ys[R.coord[D.y][k]] : "-";
      data.x.push(cx);
      data.y.push(cy);
      if (isBad) { bad.x.push(cx); bad.y.push(cy); }
      if (st === "missing") { miss.x.push(cx); miss.y.push(cy); }
      data.fill.push(st === "missing" ? "#ffffff" : colourOf(cls));
      data.text.push(small ? (isBad ? (ABBR[st] || st) : st === "missing" ? "missing" : (ABBR[cls] !== undefined ? ABBR[cls] : (cls === null ? "" : String(cls)))) : "");
      data.id.push(R.id[k]);
      data.cls.push(cls === null ? "" : String(cls));
      data.status.push(st);
      data.tip.push(`<div style="font-size:11px"><b>${esc(coordText(k))}</b><br>${esc(state.colour)}: ${esc(cls === null ? "n/a" : cls)}<br>status: ${esc(st)}` +
        (R.reason[k] ? "<br>" + esc(R.reason[k]) : "") + `<br><span style="color:#777">${esc(R.id[k])}</span></div>`);
      if (st === "missing") missing++;
      else {
        const key = cls === null ? "n/a" : cls;
        counts[key] = (counts[key] || 0) + 1;
        if (isBad) failed++;
      }
    }
    const grid = M("grid");
    grid.title.text = `${D.scene}: ${vis.length} cells` + (D.selectors.length ? " (" + D.selectors.map((d) => d + " = " + D.labels[d][state.sel[d]]).join(", ") + ")" : "");
    state.guard = true;
    const src = M("grid_src");
    src.selected.indices = [];
    src.data = data;
    M("bad_src").data = bad;
    M("miss_src").data = miss;
    state.guard = false;
    const leg = Object.entries(counts).map(([c, n]) =>
      `<span class="sw" style="background:${c === "n/a" ? "#ffffff" : colourOf(c)}"></span>${esc(c)} ${n}`);
    if (failed) leg.push(`<span class="sw" style="background:repeating-linear-gradient(45deg,#fff,#fff 2px,crimson 2px,crimson 3px);border-color:crimson"></span>not ok ${failed}`);
    if (missing) leg.push(`<span class="sw" style="border-style:dashed"></span>missing ${missing}`);
    $("mfx-legend").innerHTML = `<span class="muted">${esc(state.colour)}:</span>` + leg.join("");
    markSelected();
  }

  function markSelected() {
    const s = M("sel_src");
    const k = state.current;
    if (k === null || !state.visible.includes(k)) { s.data = { x: [], y: [] }; return; }
    const xs = D.x ? uniqueFactors(D.labels[D.x]) : ["-"];
    const ys = D.y ? uniqueFactors(D.labels[D.y]) : ["-"];
    s.data = { x: [D.x ? xs[R.coord[D.x][k]] : "-"], y: [D.y ? ys[R.coord[D.y][k]] : "-"] };
  }

  function onTap(indices) {
    if (state.guard || !indices || !indices.length) return;
    const k = state.visible[indices[0]];
    if (k !== undefined) select(k);
  }

  // ---------- one run ----------
  function select(k) {
    state.current = k;
    for (const d of D.selectors) {
      if (state.sel[d] !== R.coord[d][k]) {
        state.sel[d] = R.coord[d][k];
        const el = $("mfx-sel-" + d);
        if (el) el.value = String(R.coord[d][k]);
      }
    }
    renderGrid();
    const id = R.id[k];
    try { history.replaceState(null, "", "#run=" + id); } catch (e) { /* file:// in some browsers */ }
    $("mfx-run-head").innerHTML = `Loading run <code>${esc(id)}</code> ...`;
    if (state.cache[id]) renderRun(state.cache[id]);
    else {
      const s = document.createElement("script");
      s.src = D.runs_dir + "/" + id + ".js";
      s.onerror = () => { $("mfx-run-head").innerHTML = `No data file for run <code>${esc(id)}</code> (rebuild the explorer).`; };
      document.head.appendChild(s);
    }
  }

  function receive(id, body) {
    state.cache[id] = body;
    if (state.current !== null && R.id[state.current] === id) renderRun(body);
  }

  let plotsReady = false, pending = null;
  function onPlotsReady() {
    plotsReady = true;
    if (pending) { const b = pending; pending = null; renderRun(b); }
  }

  function f32(b64) {
    const bin = atob(b64);
    const u8 = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) u8[i] = bin.charCodeAt(i);
    return new Float32Array(u8.buffer);
  }
  function i16(c) {
    const bin = atob(c.data);
    const u8 = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) u8[i] = bin.charCodeAt(i);
    const q = new Int16Array(u8.buffer);
    const out = new Float32Array(q.length);
    for (let i = 0; i < q.length; i++) out[i] = q[i] === -32768 ? NaN : c.offset + c.scale * q[i];
    return out;
  }
  const nanToNull = (a) => Array.from(a, (v) => (isFinite(v) ? v : NaN));

  // a Range1d over the finite values of arrays (flattened), padded by 5 %
  function fit(range, arrays, pad) {
    let lo = Infinity, hi = -Infinity;
    for (const a of arrays) for (const v of a) if (isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi <= lo) { const d = Math.abs(lo) > 0 ? 0.1 * Math.abs(lo) : 1; lo -= d; hi += d; }
    const p = (pad === undefined ? 0.05 : pad) * (hi - lo);
    range.start = lo - p; range.end = hi + p;
  }

  function renderRun(body) {
    if (!plotsReady) { pending = body; return; }
    state.body = body;
    const k = state.current;
    const row = body.row || {};
    const st = row.status || "missing";
    const good = st === "ok";
    $("mfx-run-head").innerHTML =
      `<div><b>run <code>${esc(body.id)}</code></b> &middot; ${esc(coordText(k))}</div>` +
      `<div>status <span class="${good ? "st-ok" : "st-bad"}" id="mfx-status">${esc(st)}</span>` +
      (row.stop_reason ? ` (${esc(row.stop_reason)})` : "") +
      (row.t_reached !== undefined ? ` &middot; t reached ${esc(fmt(row.t_reached))}` : "") +
      (row.reason ? ` &middot; reason: <span id="mfx-reason">${esc(row.reason)}</span>` : "") +
      (body.eigen ? ` &middot; <span class="muted">linear stability engine: no time-domain run</span>` : "") +
      (!body.store && !body.eigen ? ` &middot; <span class="muted">no store</span>` : "") + `</div>` +
      `<div style="margin-top:4px"><input id="mfx-case" readonly value="${esc(body.case_line)}" onclick="this.select()">` +
      ` <button id="mfx-copy" type="button">copy</button> <span class="muted" id="mfx-copied"></span></div>`;
    $("mfx-copy").addEventListener("click", () => {
      const el = $("mfx-case");
      const done = () => { $("mfx-copied").textContent = "copied"; };
      if (navigator.clipboard && window.isSecureContext) navigator.clipboard.writeText(el.value).then(done, () => { el.select(); document.execCommand("copy"); done(); });
      else { el.select(); document.execCommand("copy"); done(); }
    });
    // outcome row
    const keys = Object.keys(row);
    const order = [...OUTCOME_KEYS_FIRST.filter((c) => keys.includes(c)), ...keys.filter((c) => !OUTCOME_KEYS_FIRST.includes(c) && c !== "run_id")];
    $("mfx-outcome").className = "";
    $("mfx-outcome").innerHTML = "<table>" + order.map((c) => `<tr><td class="k">${esc(c)}</td><td>${esc(fmt(row[c]))}</td></tr>`).join("") + "</table>";
    // series
    const S = body.series;
    const zc = M("zc_src"), za = M("za_src");
    if (S) {
      const t = nanToNull(f32(S.t));
      const vc = nanToNull(f32(S.z_center)), va = nanToNull(f32(S.log_z_asymm));
      zc.data = { t: t, v: vc };
      za.data = { t: t, v: va };
      for (const nm of ["zc_plot", "za_plot"]) fit(M(nm).x_range, [t], 0);
      fit(M("zc_plot").y_range, [vc]);
      fit(M("za_plot").y_range, [va, [-7, 0]]);
      M("zc_plot").title.text = `z_center(t)` + (S.n < S.n_full ? ` (${S.n} of ${S.n_full} samples, min/max kept)` : "");
    } else {
      zc.data = { t: [], v: [] };
      za.data = { t: [], v: [] };
      M("zc_plot").title.text = "z_center(t): no stored series";
    }
    // snapshots
    const P = body.snapshots;
    for (const nm of ["zc", "za"]) for (const side of ["w0", "w1"]) {
      const sp = M(nm + "_" + side);
      sp.visible = !!P;
      if (P) sp.location = P.window[side === "w0" ? 0 : 1];
    }
    if (P) {
      const n = P.t.length;
      const grays = (i) => { const g = Math.round(255 * (0.85 - (0.55 * i) / Math.max(n - 2, 1))); return `rgb(${g},${g},${g})`; };
      const cs = (last) => P.t.map((_, i) => (i === n - 1 ? last : grays(i)));
      const ws = P.t.map((_, i) => (i === n - 1 ? 2 : 1));
      M("ms_src").data = { xs: P.x, ys: P.z_span, c: cs("red"), w: ws };
      M("mc_src").data = { xs: P.y, ys: P.z_chord, c: cs("blue"), w: ws };
      const y0 = P.y[n - 1][0], y1 = P.y[n - 1][P.y[n - 1].length - 1], d = 0.08 * (y1 - y0);
      M("zero_src").data = { xs: [[y0 - d, y0], [y1, y1 + d]], ys: [[0, 0], [0, 0]] };
      fit(M("ms_plot").x_range, P.x, 0.03);
      fit(M("ms_plot").y_range, P.z_span, 0.08);
      fit(M("mc_plot").x_range, [[y0 - d, y1 + d]], 0.02);
      fit(M("mc_plot").y_range, [...P.z_chord, [0]], 0.08);
      const win = `t in [${fmt(P.window[0])}, ${fmt(P.window[1])}], ${n} snapshots, gray to `;
      M("ms_plot").title.text = "midspan z(x, y = 0): " + win + "red";
      M("mc_plot").title.text = "midchord z(x = 0, y): " + win + "blue";
    } else {
      for (const s of ["ms_src", "mc_src"]) M(s).data = { xs: [], ys: [], c: [], w: [] };
      M("zero_src").data = { xs: [], ys: [] };
      M("ms_plot").title.text = "midspan z(x, y = 0): no snapshots";
      M("mc_plot").title.text = "midchord z(x = 0, y): no snapshots";
    }
    // 3-D frames
    const F = body.frames;
    const slider = $("mfx-slider");
    if (F) {
      state.decoded = { x: i16(F.x), y: i16(F.y), z: i16(F.z) };
      slider.max = String(F.t.length - 1);
      state.frame = F.t.length - 1;
      slider.value = String(state.frame);
      slider.disabled = false;
      const m = M("surf_mapper");
      m.low = F.zmin; m.high = F.zmax > F.zmin ? F.zmax : F.zmin + 1e-12;
      drawFrame(true);
    } else {
      state.decoded = null;
      slider.max = "0"; slider.disabled = true;
      M("surf_src").data = { xs: [], ys: [], z: [] };
      M("span_line_src").data = { x: [], y: [] };
      M("chord_line_src").data = { x: [], y: [] };
      M("surf_plot").title.text = "3-D shape: no stored frames";
      $("mfx-slider-t").textContent = "";
    }
    // movie
    const mv = D.movies[body.id];
    $("mfx-movie").innerHTML = mv ? (mv.endsWith(".gif")
      ? `<div class="muted">movie ${esc(mv)}</div><img src="${esc(mv)}" width="420" alt="movie of the run">`
      : `<div class="muted">movie ${esc(mv)}</div><video id="mfx-video" src="${esc(mv)}" width="420" controls muted preload="metadata"></video>`)
      : `<div class="muted">no movie of this run (movie scenes write results/movies/)</div>`;
    document.body.dataset.mfxRun = body.id;
    try { performance.mark("mfx-run-" + body.id); } catch (e) { /* ignore */ }
  }

  // orthographic view: camera at azimuth a, elevation e (degrees, as matplotlib's view_init)
  function drawFrame(rescale) {
    const F = state.body && state.body.frames;
    if (!F || !state.decoded) return;
    const { x, y, z } = state.decoded;
    const ni = F.ni, nj = F.nj, nn = ni * nj;
    const a = (state.azim * Math.PI) / 180, e = (25 * Math.PI) / 180;
    const rx = -Math.sin(a), ry = Math.cos(a);
    const ux = -Math.sin(e) * Math.cos(a), uy = -Math.sin(e) * Math.sin(a), uz = Math.cos(e);
    const cx = Math.cos(e) * Math.cos(a), cy = Math.cos(e) * Math.sin(a), cz = Math.sin(e);
    // z drawn to scale unless the motion is tiny against the chord (then exaggerated)
    let xmin = Infinity, xmax = -Infinity;
    for (let i = 0; i < nn; i++) { const v = x[i]; if (v < xmin) xmin = v; if (v > xmax) xmax = v; }
    const zr = F.zmax - F.zmin;
    const zs = zr > 0 ? Math.max(1, (0.3 * (xmax - xmin)) / Math.max(Math.abs(F.zmax), Math.abs(F.zmin), zr)) : 1;
    const f = state.frame, o = f * nn * 1;
    const P = (i, j) => { const k = o + i * nj + j; return [x[k], y[k], zs * z[k]]; };
    const quads = [];
    for (let i = 0; i < ni - 1; i++) for (let j = 0; j < nj - 1; j++) {
      const c = [P(i, j), P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)];
      let depth = 0, zm = 0;
      const px = [], py = [];
      for (const p of c) {
        px.push(p[0] * rx + p[1] * ry);
        py.push(p[0] * ux + p[1] * uy + p[2] * uz);
        depth += p[0] * cx + p[1] * cy + p[2] * cz;
        zm += p[2] / zs;
      }
      quads.push([depth, px, py, zm / 4]);
    }
    quads.sort((A, B) => A[0] - B[0]);
    M("surf_src").data = { xs: quads.map((q) => q[1]), ys: quads.map((q) => q[2]), z: quads.map((q) => q[3]) };
    const line = (pts) => ({ x: pts.map((p) => p[0] * rx + p[1] * ry), y: pts.map((p) => p[0] * ux + p[1] * uy + p[2] * uz) });
    const jm = Math.floor(nj / 2), im = Math.floor(ni / 2);
    M("span_line_src").data = line([...Array(ni).keys()].map((i) => P(i, jm)));
    M("chord_line_src").data = line([...Array(nj).keys()].map((j) => P(im, j)));
    let zlo = Infinity, zhi = -Infinity;
    for (let i = o; i < o + nn; i++) { if (z[i] < zlo) zlo = z[i]; if (z[i] > zhi) zhi = z[i]; }
    const t = F.t[f];
    M("surf_plot").title.text = `3-D shape at t = ${fmt(t)}, Δz = ${fmt(zhi - zlo)}` + (zs > 1.0001 ? ` (z scaled x${fmt(+zs.toPrecision(2))})` : "");
    $("mfx-slider-t").textContent = `t = ${fmt(t)} (frame ${f + 1} of ${F.t.length})`;
    for (const nm of ["zc_now", "za_now"]) M(nm).location = t;
    if (rescale) {
      // one fixed square view for all frames of the run at this azimuth
      let u0 = Infinity, u1 = -Infinity, v0 = Infinity, v1 = -Infinity;
      for (let k = 0; k < x.length; k++) {
        if (!isFinite(z[k])) continue;
        const u = x[k] * rx + y[k] * ry, v = x[k] * ux + y[k] * uy + zs * z[k] * uz;
        if (u < u0) u0 = u; if (u > u1) u1 = u; if (v < v0) v0 = v; if (v > v1) v1 = v;
      }
      const h = 0.53 * Math.max(u1 - u0, v1 - v0, 1e-9);
      const sf = M("surf_plot");
      sf.x_range.start = 0.5 * (u0 + u1) - h; sf.x_range.end = 0.5 * (u0 + u1) + h;
      sf.y_range.start = 0.5 * (v0 + v1) - h; sf.y_range.end = 0.5 * (v0 + v1) + h;
    }
  }

  // page coordinates of a run's cell (tests and scripted clicks)
  function cellCenter(id) {
    const k = R.id.indexOf(id);
    if (k < 0) return null;
    const grid = M("grid");
    let view = null;
    try { view = Bokeh.index.get(grid); } catch (e) { view = null; }
    if (!view && Bokeh.index.all_views) view = [...Bokeh.index.all_views()].find((v) => v.model === grid);
    if (!view) return null;
    const xs = D.x ? uniqueFactors(D.labels[D.x]) : ["-"];
    const ys = D.y ? uniqueFactors(D.labels[D.y]) : ["-"];
    const fx = D.x ? xs[R.coord[D.x][k]] : "-", fy = D.y ? ys[R.coord[D.y][k]] : "-";
    const sx = view.frame.x_scale.compute(view.frame.x_range.synthetic(fx));
    const sy = view.frame.y_scale.compute(view.frame.y_range.synthetic(fy));
    const box = view.canvas_view.el.getBoundingClientRect();
    return { x: box.left + sx + window.scrollX, y: box.top + sy + window.scrollY };
  }
  function init() {
    try { performance.mark("mfx-init"); } catch (e) { /* ignore */ }
    buildControls();
    renderGrid();
    try { performance.mark("mfx-grid-filled"); } catch (e) { /* ignore */ }
    const m = /run=([0-9a-f]+)/.exec(location.hash);
    if (m && R.id.includes(m[1])) select(R.id.indexOf(m[1]));
    requestAnimationFrame(() => requestAnimationFrame(() => {
      try { performance.mark("mfx-interactive"); } catch (e) { /* ignore */ }
      window.MFX_READY = performance.now();
      document.body.dataset.mfxReady = "1";
      // now the run's plots (a second Bokeh document, its script kept as text until here)
      const el = document.getElementById("mfx-plots-script");
      if (el) new Function(el.textContent)();
      else onPlotsReady();
    }));
  }

  window.MFX = { init, plotsReady: onPlotsReady, receive, onTap, select: (id) => select(R.id.indexOf(id)), cellCenter, state };
})();
