"use strict";
// actuopt report: draws the page from the JSON in #report-data with plotly.js.
// A sweep page shows the overview (curve or map) and the details of one design, chosen
// by a click; a study page sets the studies of `actuopt run` side by side.

const DATA = JSON.parse(document.getElementById("report-data").textContent);
const STYLE = DATA.style;
const GRAVITY = 9.81;
const PLOT_CONFIG = {responsive: true, displaylogo: false};
const FPS = 60;

// ------------------------------------------------------------------ page helpers

function element(tag, attributes = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === "text") node.textContent = value;
    else node.setAttribute(key, value);
  }
  for (const child of children) node.appendChild(child);
  return node;
}

function section(title, children) {
  const node = element("section", {}, [element("h2", {text: title}), ...children]);
  document.getElementById("report").appendChild(node);
  return node;
}

function plotDiv(id, small = false) {
  return element("div", {id: id, class: small ? "plot small" : "plot"});
}

function tableOf(rows, header = null, className = "") {
  const table = element("table", {class: className});
  if (header) table.appendChild(element("tr", {}, header.map(h => element("th", {text: h}))));
  for (const row of rows) table.appendChild(element("tr", {}, row.map(c => element("td", {text: String(c)}))));
  return table;
}

function fmt(value, digits = 3) {
  return value === null || value === undefined ? "–" : Number(value).toFixed(digits);
}

// A share (0.01) as a percentage (1.00), a missing one as a dash.
function pct(value, digits = 2) {
  return value === null || value === undefined ? "–" : fmt(100 * value, digits);
}

function ratioText(value) { return String(Number(Number(value).toPrecision(6))); }

function joints(dof) { return dof === 1 ? ["hip"] : ["hip", "knee"]; }

// The joints the stance's series hold: on the planar half-robot also the front leg's
// (front_hip, front_knee), each driven by a pair of motors (DATA.motors_per_joint); a
// folder written before they were stored has the first leg's only.
function stanceJoints(series) {
  const names = DATA.joints || joints(DATA.dof);
  return series ? names.filter(j => series[`speed_${j}`] !== undefined) : names;
}
function jointLabel(joint) {
  if ((DATA.joints || []).length <= DATA.dof) return joint;
  return joint.startsWith("front_") ? `front ${joint.slice(6)}` : `hind ${joint}`;
}
function jointColour(joint) { return STYLE.joints[joint.replace("front_", "")]; }

// ------------------------------------------------------------------ series

// Series arrive as base64(gzip(float32 scales, int16 differences)); see page.py.
async function decodeSeries(info) {
  if (!info) return null;
  const text = atob(info.base64);
  const bytes = new Uint8Array(text.length);
  for (let k = 0; k < text.length; k++) bytes[k] = text.charCodeAt(k);
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
  const buffer = await new Response(stream).arrayBuffer();
  const rows = info.rows.length, samples = info.samples;
  const scales = new Float32Array(buffer, 0, info.designs * rows);
  const count = info.designs * rows * samples;
  const planes = new Uint8Array(buffer, 4 * info.designs * rows, 2 * count);  // low bytes, then high
  const deltas = new Int16Array(count);
  for (let k = 0; k < count; k++) deltas[k] = planes[k] | (planes[count + k] << 8);
  return function design(index) {
    const out = {};
    info.rows.forEach((name, r) => {
      const start = (index * rows + r) * samples, scale = scales[index * rows + r];
      const values = new Array(samples);
      let code = 0;
      for (let k = 0; k < samples; k++) {
        code = ((code + deltas[start + k]) << 16) >> 16;  // int16 wrap-around, as written
        values[k] = code * scale;
      }
      out[name] = values;
    });
    return out;
  };
}

// ------------------------------------------------------------------ header

// The run's facts and the parameters come after the answer and the pictures, in a
// section of their own (the page opens with the answer); the full configuration folded.
function drawParameters(facts) {
  const rows = [["preset", facts.preset], ["description", facts.description],
    ["designs", `${facts.designs} (${facts.solved} solved)`], ["finished", facts.finished],
    ["run time", facts.elapsed], ["actuopt version", facts.version],
    ["config fingerprint", facts.fingerprint]];
  const grid = element("div", {class: "params-grid"}, [element("div", {class: "params"},
    [element("h3", {text: "run"}), tableOf(rows, null, "facts")])]);
  for (const [name, rows] of Object.entries(DATA.parameters)) {
    grid.appendChild(element("div", {class: "params"}, [element("h3", {text: name}), tableOf(rows, null, "params")]));
  }
  const config = element("details", {}, [element("summary", {text: "resolved configuration (JSON)"}),
    element("pre", {text: DATA.config_text})]);
  section("Run and parameters", [grid, config]);
}

function drawAnswer() {
  const box = element("div", {class: "answer", id: "answer"}, DATA.answer.map(s => element("p", {text: s})));
  const children = [box];
  if (DATA.top.length) {
    children.push(tableOf(DATA.top.map(r => [r.ratio, fmt(r.height_m), fmt(-r.loss_pct, 2) + " %"]),
      ["design", "height [m]", "vs best"]));
  }
  if (DATA.ridge.length) {
    const ridge = tableOf(DATA.ridge.map(r => [ratioText(r.hip_ratio), ratioText(r.knee_ratio), fmt(r.height_m)]),
      ["hip ratio", "best knee ratio", "height [m]"]);
    children.push(element("details", DATA.ridge.length <= 12 ? {open: ""} : {}, [
      element("summary", {text: `Ridge: the best knee ratio for each hip ratio (${DATA.ridge.length})`}), ridge]));
  }
  section("The answer", children);
}

// ------------------------------------------------------------------ overview

const T = DATA.table || {};
const designCount = T.hip_ratio ? T.hip_ratio.length : 0;
const indices = [...Array(designCount).keys()];

function hoverText(i) {
  const ratio = DATA.dof === 1 ? `ratio ${T.hip_ratio[i]}` : `hip ${T.hip_ratio[i]}, knee ${T.knee_ratio[i]}`;
  if (!T.success[i]) return `${ratio}<br>${T.status[i]}`;
  return [ratio, `height ${fmt(T.height_m[i])} m`, `checked ${fmt(T.checked_height_m[i])} m`,
    `re-simulated ${fmt(T.resim_height_m[i])} m open loop (${pct(T.resim_error[i])} % off)`,
    `tracked ${fmt(T.tracked_height_m[i])} m, feedback ${pct(T.feedback_energy[i])} % of the work`,
    `check error ${pct(T.check_error[i])} %`, mujocoText(i),
    `takeoff ${fmt(T.takeoff_velocity_mps[i], 2)} m/s, stance ${fmt(T.stance_time_s[i])} s`,
    `flags: ${T.flags[i] || "none"}`, `artefact: ${T.artefact[i] || "none"}`, T.status[i]].join("<br>");
}

// The third replay, in MuJoCo, beside the check's two (or why the design has none).
function mujocoText(i) {
  if (!T.mujoco_height_m || !Number.isFinite(T.mujoco_height_m[i]))
    return `MuJoCo: ${(T.mujoco_status && T.mujoco_status[i]) || "not replayed"}`;
  return `MuJoCo ${fmt(T.mujoco_height_m[i])} m (${pct(T.mujoco_error[i])} % off), ` +
    `touchdown ${fmt(T.mujoco_peak_foot_force_n[i], 0)} N`;
}

function pick(predicate) { return indices.filter(predicate); }

function markerTrace(name, chosen, x, y, marker) {
  return {type: "scatter", mode: "markers", name: name, x: chosen.map(x), y: chosen.map(y),
    customdata: chosen, text: chosen.map(hoverText), hovertemplate: "%{text}<extra></extra>", marker: marker};
}

function heightOf(i) { return T.height_m[i]; }

function drawCurve() {
  section("Height vs gear ratio", [element("p", {class: "note",
    text: "Click a design to show its details below. Failed designs sit at 0 (red ×); flagged ones are circled."}),
    plotDiv("overview-curve")]);
  const solved = pick(i => T.success[i]);
  const x = i => T.hip_ratio[i];
  const traces = [
    {...markerTrace("optimized", solved, x, heightOf, {color: STYLE.joints.hip, size: 7}),
      mode: "lines+markers", line: {color: STYLE.joints.hip}},
    {type: "scatter", mode: "lines", name: "re-simulated", x: solved.map(x),
      y: solved.map(i => T.resim_height_m[i]), line: {color: "#555", dash: "dot"}, hoverinfo: "skip"},
    markerTrace("failed the re-simulation check", pick(i => T.success[i] && T.checked_height_m[i] === null),
      x, heightOf, {color: "#888", size: 5}),
    markerTrace("flagged", pick(i => T.warning[i]), x, heightOf,
      {color: "black", size: 13, symbol: "circle-open"}),
    markerTrace("failed", pick(i => !T.success[i]), x, () => 0, {color: "red", size: 10, symbol: "x"}),
  ];
  if (DATA.best !== null) traces.push(markerTrace("best", [DATA.best], x, i => T[DATA.ranking_column][i],
    {color: "orange", size: 16, symbol: "star", line: {color: "black", width: 1}}));
  traces.push({...markerTrace("shown below", [], x, heightOf,
    {color: "rgba(0,0,0,0)", size: 18, line: {color: "black", width: 2}}), hoverinfo: "skip"});
  Plotly.newPlot("overview-curve", traces, {
    xaxis: {title: {text: "gear ratio"}}, yaxis: {title: {text: "jump height [m]"}},
    margin: {t: 30}, hovermode: "closest", legend: {orientation: "h"}}, PLOT_CONFIG);
  onDesignClick("overview-curve");
}

function grid() {
  const hips = [...new Set(T.hip_ratio)].sort((a, b) => a - b);
  const knees = [...new Set(T.knee_ratio)].sort((a, b) => a - b);
  const z = knees.map(() => hips.map(() => null));
  for (const i of indices) {
    if (T.success[i]) z[knees.indexOf(T.knee_ratio[i])][hips.indexOf(T.hip_ratio[i])] = T.height_m[i];
  }
  return {hips, knees, z};
}

function drawMap() {
  section("Height over (hip, knee)", [element("p", {class: "note",
    text: "Optimizer heights. Click a design in the map or on the surface to show its details below."}),
    element("div", {class: "row"}, [plotDiv("overview-contour"), plotDiv("overview-surface")])]);
  const {hips, knees, z} = grid();
  const hip = i => T.hip_ratio[i], knee = i => T.knee_ratio[i];
  const low = Math.max(hips[0], knees[0]), high = Math.min(hips[hips.length - 1], knees[knees.length - 1]);
  const traces = [
    {type: "contour", x: hips, y: knees, z: z, colorscale: "Viridis", ncontours: 20,
      colorbar: {title: {text: "height [m]"}}, hovertemplate: "hip %{x}, knee %{y}: %{z:.3f} m<extra></extra>"},
    markerTrace("designs", indices, hip, knee, {color: "rgba(255,255,255,0.35)", size: 5}),
    {type: "scatter", mode: "lines", name: "equal ratios", x: [low, high], y: [low, high],
      line: {color: "black", dash: "dot"}, hoverinfo: "skip"},
    {type: "scatter", mode: "lines+markers", name: "ridge (best knee per hip)",
      x: DATA.ridge.map(r => r.hip_ratio), y: DATA.ridge.map(r => r.knee_ratio),
      line: {color: "white", dash: "dash"}, marker: {size: 5, color: "white"}, hoverinfo: "skip"},
    markerTrace("flagged", pick(i => T.warning[i]), hip, knee, {color: "white", size: 11, symbol: "circle-open"}),
    markerTrace("failed", pick(i => !T.success[i]), hip, knee, {color: "red", size: 10, symbol: "x"}),
    markerTrace("failed the re-simulation check", pick(i => T.success[i] && T.checked_height_m[i] === null),
      hip, knee, {color: "#999", size: 4}),
  ];
  if (DATA.best !== null) traces.push(markerTrace("best", [DATA.best], hip, knee,
    {color: "orange", size: 18, symbol: "star", line: {color: "black", width: 1}}));
  traces.push({...markerTrace("shown below", [], hip, knee,
    {color: "rgba(0,0,0,0)", size: 20, line: {color: "black", width: 2.5}}), hoverinfo: "skip"});
  Plotly.newPlot("overview-contour", traces, {
    xaxis: {title: {text: "hip gear ratio"}}, yaxis: {title: {text: "knee gear ratio"}},
    margin: {t: 30}, height: 560, hovermode: "closest",
    legend: {orientation: "h", y: -0.22, bgcolor: "#c8c8c8"}}, PLOT_CONFIG);
  onDesignClick("overview-contour");

  const solved = pick(i => T.success[i]);
  const points3d = (name, chosen, marker, mode = "markers") => ({type: "scatter3d", mode: mode, name: name,
    x: chosen.map(hip), y: chosen.map(knee), z: chosen.map(heightOf), customdata: chosen,
    text: chosen.map(hoverText), hovertemplate: "%{text}<extra></extra>", marker: marker});
  const equal = solved.filter(i => T.hip_ratio[i] === T.knee_ratio[i]).sort((a, b) => T.hip_ratio[a] - T.hip_ratio[b]);
  const surface = [
    {type: "surface", x: hips, y: knees, z: z, colorscale: "Viridis", showscale: false,
      hovertemplate: "hip %{x}, knee %{y}: %{z:.3f} m<extra></extra>"},
    points3d("designs", solved, {size: 2.5, color: "black"}),
    {...points3d("equal ratios", equal, {size: 2, color: "black"}, "lines"), line: {color: "black", width: 5, dash: "dot"}},
    points3d("flagged", pick(i => T.warning[i] && T.success[i]), {size: 6, color: "white", symbol: "circle-open"}),
  ];
  if (DATA.best !== null) surface.push(points3d("best", [DATA.best], {size: 7, color: "orange", symbol: "diamond"}));
  Plotly.newPlot("overview-surface", surface, {margin: {t: 10, l: 0, r: 0, b: 0}, height: 560, showlegend: false,
    scene: {xaxis: {title: {text: "hip ratio"}}, yaxis: {title: {text: "knee ratio"}},
      zaxis: {title: {text: "height [m]"}}}}, PLOT_CONFIG);
  onDesignClick("overview-surface");
}

function nearestDesign(x, y) {
  let best = null, distance = Infinity;
  for (const i of indices) {
    const d = (T.hip_ratio[i] - x) ** 2 + (DATA.dof === 1 ? 0 : (T.knee_ratio[i] - y) ** 2);
    if (d < distance) { best = i; distance = d; }
  }
  return best;
}

function onDesignClick(id) {
  document.getElementById(id).on("plotly_click", event => {
    const point = event.points[0];
    const index = Number.isInteger(point.customdata) ? point.customdata
      : nearestDesign(point.x, DATA.dof === 1 ? 0 : point.y);
    if (index !== null) selectDesign(index);
  });
}

// ------------------------------------------------------------------ one design

let designSeries = null;
let animation = null;

function drawDetailSections() {
  const names = stanceJoints(null);
  section("Design details", [
    element("p", {id: "detail-title"}),
    element("h3", {text: "Torque–speed planes (joint side), coloured by time" +
      (DATA.motors_per_joint > 1 ? `; each joint's box is its ${DATA.motors_per_joint} motors'` : "")}),
    element("p", {class: "note", text: "Shading: the box (torque and speed limits)" +
      (DATA.envelopes[0].line ? ", darker where the voltage band allows too; blue: unattainable." : "; blue: unattainable.")}),
    element("div", {class: "row"}, names.map(j => plotDiv(`torque-speed-${j}`))),
    element("h3", {text: "Time series over the stance"}),
    element("div", {class: "row"}, ["angles", "speeds", "torques", "force", "power"].map(n => plotDiv(`series-${n}`, true))),
    element("p", {class: "note", id: "power-note", text: `Power: mechanical = joint torque × joint speed (solid); ` +
      `${DATA.power.how} (dashed).`}),
    element("h3", {text: (DATA.pose_series ? "The jump: the body and its legs, stance from the solution, " +
      "flight with the legs held" : "The jump: stance from the solution, flight by projectile motion") +
      (DATA.landing && DATA.touchdown_series ? ", then the touchdown and the landing stance to rest" : "")}),
    element("div", {class: "controls"}, [
      element("button", {id: "play", type: "button", text: "Play"}),
      element("input", {id: "time-slider", type: "range", min: "0", max: "0", value: "0", step: "1"}),
      element("span", {id: "time-label"}),
      element("label", {text: "speed "}, [element("select", {id: "speed"},
        [["0.1", "0.1×"], ["0.25", "0.25×"], ["1", "1×"]].map(([v, t]) => element("option", {value: v, text: t})))]),
    ]),
    plotDiv("animation"),
  ].concat(DATA.landing ? landingDetails() : []));
  document.getElementById("speed").value = "0.25";
  document.getElementById("play").addEventListener("click", togglePlay);
  document.getElementById("time-slider").addEventListener("input", event => {
    stopPlaying();
    showFrame(Number(event.target.value));
  });
}

function gears(i) { return DATA.dof === 1 ? [T.hip_ratio[i]] : [T.hip_ratio[i], T.knee_ratio[i]]; }
// Each stance joint's gear: the design's, and the front leg's own where leg.front_ratios sets them.
function jointGears(i) {
  const own = gears(i);
  return (DATA.joints || joints(DATA.dof)).length > own.length ? own.concat(DATA.front_ratios || own) : own;
}

function selectDesign(i) {
  const title = document.getElementById("detail-title");
  const ratio = DATA.dof === 1 ? `gear ratio ${T.hip_ratio[i]}` : `hip ${T.hip_ratio[i]}, knee ${T.knee_ratio[i]}`;
  const index = DATA.series_index[i];
  if (!T.success[i] || index === null || !designSeries) {
    const why = T.success[i] ? "no time series stored" : T.status[i];
    title.textContent = `Design ${ratio}: ${why}` + (designSeries ? " (the plots below still show the design before)" : "");
    return;
  }
  title.textContent = `Design ${ratio}: ${fmt(T.height_m[i])} m (checked ${fmt(T.checked_height_m[i])} m), ` +
    `stance ${fmt(T.stance_time_s[i])} s, flags: ${T.flags[i] || "none"}` + (i === DATA.best ? " — the best design" : "") +
    landingText(i);
  const series = designSeries(index);
  for (const id of ["overview-curve", "overview-contour"]) {
    const div = document.getElementById(id);
    if (!div) continue;
    const last = div.data.length - 1;
    const y = DATA.dof === 1 ? [T.height_m[i]] : [T.knee_ratio[i]];
    Plotly.restyle(div, {x: [[T.hip_ratio[i]]], y: [y], customdata: [[i]]}, [last]);
  }
  const names = stanceJoints(null), shown = stanceJoints(series);
  names.forEach((joint, j) => shown.includes(joint) ? drawTorqueSpeed(joint, j, jointGears(i)[j], series)
    : emptyPlot(`torque-speed-${joint}`, `no ${jointLabel(joint)} series in this folder (sweep again to draw it)`));
  drawTimeSeries(series, jointGears(i));
  electricalNote(i);
  setupAnimation(series, T.takeoff_velocity_mps[i]);
  if (DATA.landing) drawDesignLanding(i, series);
}

// The design's electrical figures (motor side), where the motor has electrical data.
function electricalNote(i) {
  const note = document.getElementById("power-note");
  const base = `Power: mechanical = joint torque × joint speed (solid); ${DATA.power.how} (dashed).`;
  const energy = T.electrical_energy_j ? T.electrical_energy_j[i] : null;
  if (energy === null || energy === undefined || !Number.isFinite(energy)) { note.textContent = base; return; }
  const heat = Number.isFinite(T.hip_temperature_rise_k[i])
    ? `, winding temperature rise ${fmt(T.hip_temperature_rise_k[i], 2)} K (hip)` : "";
  note.textContent = `${base} This design draws ${fmt(energy)} J of electrical energy ` +
    `(copper loss ${fmt(T.copper_loss_j[i])} J), peak power ${fmt(T.peak_motoring_power_w[i])} W ` +
    `motoring and ${fmt(T.peak_regen_power_w[i])} W regenerating, peak phase current ` +
    `${fmt(T.hip_peak_current_a[i])} A (hip, motor side)${heat}.`;
}

// The design's touchdown (task.landing), in a word: its numbers are in its landing table.
function landingText(i) {
  const L = DATA.landing;
  if (!L || T.touchdown_speed_mps[i] === null) return "";
  return T.landable[i] === 1 ? "; lands its own jump" : "; cannot land its own jump";
}

// ------------------------------------------------------------------ one design's landing

// A stored time row that ends after zero: a pad simulation or a landing stance the
// design has (a design without one has its row all zero; an older folder, none).
function endsAfterZero(times) { return Boolean(times) && times[times.length - 1] > 0; }

function hasLandingStance(series) { return endsAfterZero(series.landing_t); }

function landingDetails() {
  return [
    element("h3", {text: "Landing: the touchdown after this design's own jump"}),
    element("p", {class: "note", text: "The rigid impact at touchdown (Λ: the foot's effective mass " +
      "with the rotors free; Λ_L: the leg locked; ξ = 1 − Λ/Λ_L), the foot pad with the motors " +
      "passive and backdriven (its peak input-gear torque decides gearbox_overload), and the landing " +
      "stance that brakes the leg to rest inside the motor envelope with the least peak input-gear " +
      "torque (re-simulated, like the jump). Input-gear torque = motor torque − Jr·g·(joint " +
      "acceleration), motor side; red dotted: the failure torque."}),
    element("div", {id: "landing-numbers"}),
    element("div", {class: "row"}, [plotDiv("landing-pad", true), plotDiv("landing-stance", true)]),
  ];
}

function landingRows(i) {
  const L = DATA.landing, names = joints(DATA.dof);
  const perJoint = column => names.map(j => fmt(T[`${j}_${column}`][i])).join(" / ");
  const limit = L.failure_torque_nm ? L.failure_torque_nm.join(" / ") : "not set";
  const lands = T.landable[i] === 1 ? "yes" : T.landable[i] === 0 ? "no" : "–";
  return [
    ["touchdown speed sqrt(2·g·h)", `${fmt(T.touchdown_speed_mps[i])} m/s`],
    ["effective mass Λ (rotors free) / locked mass Λ_L", `${fmt(T.effective_mass_kg[i])} / ${fmt(T.locked_mass_kg[i])} kg`],
    ["impact mitigation factor ξ", fmt(T.impact_mitigation_factor[i])],
    ["impulse Λ·v / energy lost Λ·v²/2", `${fmt(T.impulse_ns[i])} N·s / ${fmt(T.energy_lost_j[i])} J`],
    ["peak pad force", `${fmt(T.peak_ground_force_n[i], 1)} N`],
    [`peak input-gear torque on the pad (${names.join(" / ")}, motor side)`, `${perJoint("peak_input_torque_nm")} N·m`],
    ["failure torque (gearbox.failure_torque) / smallest margin", `${limit} N·m / ${fmt(T.input_torque_margin_nm[i])} N·m`],
    ["landing stance", Number.isFinite(T.landing_stance_time_s[i])
      ? `${T.landing_status[i]}, ${fmt(T.landing_stance_time_s[i])} s to rest, peak input-gear torque ` +
        `${fmt(T.landing_stance_input_torque_nm[i])} N·m, check error ${pct(T.landing_check_error[i])} %`
      : (T.landing_status[i] || "not solved")],
    ["lands its own jump (landable)", lands],
    ["largest fall the landing stance brakes", `${fmt(T.max_landing_height_m[i])} m` +
      (Number.isFinite(T.max_landing_check_error[i]) ? ` (check error ${pct(T.max_landing_check_error[i])} %)` : "")],
  ];
}

function failureLines(span) {
  const limits = DATA.landing.failure_torque_nm;
  if (!limits) return [];
  return limits.flatMap((limit, j) => [limit, -limit].map(y => ({type: "line", xref: "x", yref: "y",
    x0: span[0], x1: span[1], y0: y, y1: y, line: {color: "red", width: 1, dash: "dot"},
    name: `failure ${joints(DATA.dof)[j]}`})));
}

function emptyPlot(id, title) {
  Plotly.react(id, [], {title: {text: title}, margin: {t: 35}, xaxis: {visible: false},
    yaxis: {visible: false}}, PLOT_CONFIG);
}

function drawDesignLanding(i, series) {
  const holder = document.getElementById("landing-numbers");
  const assessed = T.touchdown_speed_mps[i] !== null;
  holder.replaceChildren(tableOf(assessed ? landingRows(i)
    : [["landing", `not assessed: ${T.landing_status[i] || "no landing numbers"}`]], null, "facts"));
  const names = joints(DATA.dof);
  let why = null;
  if (!DATA.touchdown_series) why = "no touchdown series in this folder (written by an older actuopt; sweep again to draw it)";
  else if (!endsAfterZero(series.pad_t)) why = `no landing: ${T.landing_status[i] || "not assessed"}`;
  if (why) {
    for (const id of ["landing-pad", "landing-stance"]) emptyPlot(id, why);
    return;
  }
  const layout = (title, xTitle, span) => ({title: {text: title}, margin: {t: 35, b: 40},
    xaxis: {title: {text: xTitle}}, yaxis: {title: {text: "input gear [N·m, motor side]"}},
    legend: {orientation: "h", y: -0.45}, shapes: failureLines(span)});
  const ms = series.pad_t.map(t => 1000 * t);
  const pad = names.map(j => ({type: "scatter", mode: "lines", name: `${j} input gear`, x: ms,
    y: series[`pad_input_torque_${j}`], line: {color: STYLE.joints[j]}}));
  pad.push({type: "scatter", mode: "lines", name: "pad force [N]", x: ms, y: series.pad_force,
    yaxis: "y2", line: {color: "#333", dash: "dash"}});
  const padLayout = layout("impact on the pad (motors passive)", "time after touchdown [ms]",
    [ms[0], ms[ms.length - 1]]);
  // Both axes symmetric about zero, so that their zeros line up.
  const torquePeak = 1.1 * Math.max(...(DATA.landing.failure_torque_nm || [0]),
    ...names.flatMap(j => series[`pad_input_torque_${j}`].map(Math.abs)));
  const forcePeak = 1.1 * Math.max(...series.pad_force.map(Math.abs)) || 1;
  padLayout.yaxis.range = [-torquePeak, torquePeak];
  padLayout.yaxis2 = {title: {text: "pad force [N]"}, overlaying: "y", side: "right", showgrid: false,
    range: [-forcePeak, forcePeak], zeroline: false};
  Plotly.react("landing-pad", pad, padLayout, PLOT_CONFIG);
  if (!hasLandingStance(series)) {
    emptyPlot("landing-stance", `landing stance: no solution (${T.landing_status[i] || "not solved"})`);
    return;
  }
  const t = series.landing_t;
  Plotly.react("landing-stance", names.map(j => ({type: "scatter", mode: "lines", name: `${j} input gear`,
    x: t, y: series[`landing_input_torque_${j}`], line: {color: STYLE.joints[j]}})),
    layout("landing stance to rest", "time after touchdown [s]", [t[0], t[t.length - 1]]), PLOT_CONFIG);
}

function drawTorqueSpeed(joint, j, gear, series) {
  const shape = DATA.envelopes[j % DATA.envelopes.length], motors = DATA.motors_per_joint || 1;
  const spanSpeed = 1.15 * shape.max_speed / gear, spanTorque = 1.15 * motors * shape.max_torque * gear;
  const polygon = (points, colour, name) => ({type: "scatter", mode: "lines", fill: "toself", name: name,
    x: points.speed.map(w => w / gear), y: points.torque.map(t => motors * t * gear),
    fillcolor: colour, line: {width: 0, color: colour}, hoverinfo: "skip"});
  const traces = [
    {type: "scatter", mode: "lines", fill: "toself", name: "unattainable", fillcolor: STYLE.unattainable,
      line: {width: 0}, hoverinfo: "skip", x: [-spanSpeed, spanSpeed, spanSpeed, -spanSpeed, -spanSpeed],
      y: [-spanTorque, -spanTorque, spanTorque, spanTorque, -spanTorque]},
    polygon(shape.box, STYLE.box, "box (torque, speed)"),
  ];
  if (shape.line) traces.push(polygon(shape.line, STYLE.line, "with the voltage band"));
  traces.push({type: "scatter", mode: "lines+markers", name: "path", x: series[`speed_${joint}`],
    y: series[`torque_${joint}`], line: {color: "#777", width: 1},
    marker: {color: series.t, colorscale: STYLE.time_scales[joint.replace("front_", "")], size: 7,
      colorbar: {title: {text: "time [s]"}, x: 1.02}},
    hovertemplate: "speed %{x:.2f} rad/s<br>torque %{y:.2f} N·m<br>t %{marker.color:.3f} s<extra></extra>"});
  const label = jointLabel(joint);
  Plotly.react(`torque-speed-${joint}`, traces, {
    title: {text: `${label}, gear ${gear}`}, showlegend: true, legend: {orientation: "h", y: -0.25},
    xaxis: {title: {text: `${label} speed [rad/s, joint side]`}, range: [-spanSpeed, spanSpeed], zeroline: true},
    yaxis: {title: {text: `${label} torque [N·m, joint side]`}, range: [-spanTorque, spanTorque], zeroline: true},
    margin: {t: 40}}, PLOT_CONFIG);
}

function drawTimeSeries(series, gearRatios) {
  const names = stanceJoints(series), motors = DATA.motors_per_joint || 1;
  const style = joint => ({color: jointColour(joint), dash: joint.startsWith("front_") ? "dot" : "solid"});
  const perJoint = (prefix, scale = 1) => names.map(joint => ({type: "scatter", mode: "lines", name: jointLabel(joint),
    x: series.t, y: series[`${prefix}_${joint}`].map(v => v * scale), line: style(joint)}));
  const layout = (title, unit) => ({title: {text: title}, margin: {t: 35, b: 40},
    xaxis: {title: {text: "time in stance [s]"}}, yaxis: {title: {text: unit}},
    legend: {orientation: "h", y: -0.45}});
  Plotly.react("series-angles", perJoint("angle", 180 / Math.PI), layout("joint angles", "from horizontal [deg]"), PLOT_CONFIG);
  Plotly.react("series-speeds", perJoint("speed"), layout("speeds (joint side)", "rad/s"), PLOT_CONFIG);
  Plotly.react("series-torques", perJoint("torque"), layout("torques (joint side)", "N·m"), PLOT_CONFIG);
  Plotly.react("series-force", [{type: "scatter", mode: "lines", name: "ground force", x: series.t,
    y: series.ground_force, line: {color: "#333"}}], layout("ground force", "N"), PLOT_CONFIG);
  const power = [];
  names.forEach((joint, j) => {
    const torque = series[`torque_${joint}`], speed = series[`speed_${joint}`];
    const mechanical = torque.map((tau, k) => tau * speed[k]);
    // Each of the joint's motors carries 1/motors of its torque: the copper loss of them all.
    const loss = torque.map(tau => motors * DATA.power.coefficient * (tau / motors / gearRatios[j]) ** 2);
    power.push({type: "scatter", mode: "lines", name: `${jointLabel(joint)} mechanical`, x: series.t, y: mechanical,
      line: style(joint)});
    power.push({type: "scatter", mode: "lines", name: `${jointLabel(joint)} electrical` + (DATA.power.estimate ? " (estimate)" : ""),
      x: series.t, y: mechanical.map((p, k) => p + loss[k]), line: {color: jointColour(joint), dash: "dash"}});
  });
  Plotly.react("series-power", power, layout("power", "W"), PLOT_CONFIG);
}

// ------------------------------------------------------------------ the animation

function interpolate(times, values, t) {
  if (t <= times[0]) return values[0];
  for (let k = 1; k < times.length; k++) {
    if (t <= times[k]) {
      const share = (t - times[k - 1]) / ((times[k] - times[k - 1]) || 1);
      return values[k - 1] + share * (values[k] - values[k - 1]);
    }
  }
  return values[values.length - 1];
}

// Leg points per frame: stance from the stored solution, then the takeoff pose flying
// as a projectile with the takeoff velocity (as the GIF of the PNG figures does), then,
// where the design lands, the landing stance from touchdown to rest.
function jumpFrames(series, takeoffVelocity) {
  const stanceEnd = series.t[series.t.length - 1];
  const rise = Math.max(takeoffVelocity || 0, 0);
  const touchdown = stanceEnd + 2 * rise / GRAVITY;
  const landingEnd = hasLandingStance(series) ? series.landing_t[series.landing_t.length - 1] : 0;
  const frames = [];
  for (let t = 0; t <= touchdown + landingEnd + 1e-9; t += 1 / FPS) {
    if (t > touchdown && landingEnd > 0) {
      const since = t - touchdown;
      const at = name => interpolate(series.landing_t, series[`landing_${name}`], since);
      frames.push({t: t, phase: "landing", since: since,
        x: [0, at("knee_x"), at("foot_x")], y: [at("hip_y"), at("knee_y"), 0]});
      continue;
    }
    const s = Math.min(t, stanceEnd);
    const lift = t > stanceEnd ? rise * (t - stanceEnd) - 0.5 * GRAVITY * (t - stanceEnd) ** 2 : 0;
    const at = name => interpolate(series.t, series[name], s);
    frames.push({t: t, phase: t > stanceEnd ? "flight" : "stance",
      x: [0, at("knee_x"), at("foot_x")], y: [at("hip_y") + lift, at("knee_y") + lift, lift]});
  }
  return frames;
}

// On the planar base: the stored outline (the body's four corners, then each leg's hip,
// knee and foot) from the start to the touchdown, the flight as the program models it.
function planarFrames(series) {
  const points = Object.keys(series).filter(key => /^pose_x\d+$/.test(key)).length;
  const times = series.pose_t, stanceEnd = series.t[series.t.length - 1];
  const end = times[times.length - 1], frames = [];
  const chain = (ids, t) => [ids.map(k => interpolate(times, series[`pose_x${k}`], t)),
    ids.map(k => interpolate(times, series[`pose_z${k}`], t))];
  const legs = [];
  for (let first = 4; first + 2 < points; first += 3) legs.push([first, first + 1, first + 2]);
  for (let t = 0; t <= end + 1e-9; t += 1 / FPS) {
    frames.push({t: t, phase: t > stanceEnd ? "flight" : "stance",
      lines: [chain([0, 1, 2, 3, 0], t), ...legs.map(ids => chain(ids, t))]});
  }
  return frames;
}

function setupPlanarAnimation(series) {
  const frames = planarFrames(series);
  const xs = frames.flatMap(f => f.lines.flatMap(line => line[0]));
  const zs = frames.flatMap(f => f.lines.flatMap(line => line[1]));
  const left = Math.min(...xs) - 0.1, right = Math.max(...xs) + 0.1;
  animation = {frames: frames, frame: 0, playing: false, last: null};
  document.getElementById("time-slider").max = String(frames.length - 1);
  const colours = [jointColour("hip"), jointColour("knee")];
  Plotly.react("animation", [
    {type: "scatter", mode: "lines", x: [left, right], y: [0, 0], line: {color: "#555"}, hoverinfo: "skip", name: "ground"},
    {type: "scatter", mode: "lines", x: frames[0].lines[0][0], y: frames[0].lines[0][1], name: "body",
      line: {color: "#333", width: 3}},
    ...frames[0].lines.slice(1).map((line, k) => ({type: "scatter", mode: "lines+markers", x: line[0], y: line[1],
      name: frames[0].lines.length > 2 ? ["hind leg", "front leg"][k] : "leg",
      line: {color: colours[k], width: 5}, marker: {size: 8}})),
  ], {showlegend: true, legend: {orientation: "h", y: -0.2}, margin: {t: 10}, height: 480,
    xaxis: {range: [left, right], title: {text: "x [m], forward"}},
    yaxis: {range: [Math.min(0, ...zs) - 0.05, Math.max(...zs) + 0.05], title: {text: "z [m]"}, scaleanchor: "x"}},
    PLOT_CONFIG);
  showFrame(0);
}

function setupAnimation(series, takeoffVelocity) {
  stopPlaying();
  if (series.pose_t) { setupPlanarAnimation(series); return; }
  const frames = jumpFrames(series, takeoffVelocity);
  const top = Math.max(...frames.map(f => Math.max(...f.y))) + 0.05;
  const reach = Math.max(...frames.map(f => Math.max(...f.x.map(Math.abs)))) + 0.1;
  animation = {frames: frames, frame: 0, playing: false, last: null};
  const slider = document.getElementById("time-slider");
  slider.max = String(frames.length - 1);
  Plotly.react("animation", [
    {type: "scatter", mode: "lines", x: [-reach, reach], y: [0, 0], line: {color: "#555"}, hoverinfo: "skip", name: "ground"},
    {type: "scatter", mode: "lines+markers", x: frames[0].x, y: frames[0].y, name: "leg",
      line: {color: STYLE.joints.hip, width: 5}, marker: {size: 9}},
    {type: "scatter", mode: "markers", x: [frames[0].x[0]], y: [frames[0].y[0]], name: "body",
      marker: {symbol: "square", size: 22, color: "#333"}},
  ], {showlegend: false, margin: {t: 10}, height: 480,
    xaxis: {range: [-reach, reach], title: {text: "x [m]"}},
    yaxis: {range: [-0.05, top], title: {text: "height [m]"}, scaleanchor: "x"}}, PLOT_CONFIG);
  showFrame(0);
}

const SERIES_PLOTS = ["series-angles", "series-speeds", "series-torques", "series-force", "series-power"];
const CURSOR_INTERVAL_MS = 100;  // moving the time cursor redraws five plots: not every frame
let cursorDrawn = 0;

function showFrame(index) {
  const frame = animation.frames[index];
  animation.frame = index;
  const lines = frame.lines || [[frame.x, frame.y], [[frame.x[0]], [frame.y[0]]]];  // the rail: leg, body
  Plotly.restyle("animation", {x: lines.map(line => line[0]), y: lines.map(line => line[1])},
    lines.map((_, k) => k + 1));
  document.getElementById("time-slider").value = String(index);
  document.getElementById("time-label").textContent = `t = ${frame.t.toFixed(3)} s (${frame.phase}` +
    (frame.phase === "landing" ? `, ${frame.since.toFixed(3)} s after touchdown)` : ")");
  if (!animation.playing || performance.now() - cursorDrawn > CURSOR_INTERVAL_MS) drawCursor(frame);
}

function drawCursor(frame) {
  cursorDrawn = performance.now();
  const cursor = {type: "line", xref: "x", yref: "paper", x0: frame.t, x1: frame.t, y0: 0, y1: 1,
    line: {color: "#999", width: 1}, visible: frame.phase === "stance"};
  for (const id of SERIES_PLOTS) Plotly.relayout(id, {shapes: [cursor]});
  const landing = document.getElementById("landing-stance");
  if (landing && landing.data && landing.data.length) {
    const time = frame.phase === "landing" ? frame.since : 0;
    const shapes = (landing.layout.shapes || []).filter(shape => shape.name !== "cursor");
    shapes.push({type: "line", name: "cursor", xref: "x", yref: "paper", x0: time, x1: time, y0: 0, y1: 1,
      line: {color: "#999", width: 1}, visible: frame.phase === "landing"});
    Plotly.relayout(landing, {shapes: shapes});
  }
}

function step(now) {
  if (!animation.playing) return;
  const speed = Number(document.getElementById("speed").value);
  if (animation.last !== null) animation.clock += (now - animation.last) / 1000 * speed;
  animation.last = now;
  const index = Math.floor(animation.clock * FPS);
  if (index >= animation.frames.length) { showFrame(animation.frames.length - 1); stopPlaying(); return; }
  if (index !== animation.frame) showFrame(index);
  requestAnimationFrame(step);
}

function togglePlay() {
  if (!animation) return;
  if (animation.playing) { stopPlaying(); return; }
  if (animation.frame >= animation.frames.length - 1) showFrame(0);
  animation.playing = true;
  animation.last = null;
  animation.clock = animation.frame / FPS;
  document.getElementById("play").textContent = "Pause";
  requestAnimationFrame(step);
}

function stopPlaying() {
  if (!animation) return;
  if (animation.playing) drawCursor(animation.frames[animation.frame]);
  animation.playing = false;
  document.getElementById("play").textContent = "Play";
}

// ------------------------------------------------------------------ a study of several sweeps

function drawStudy() {
  if (DATA.answer.length) {
    section("The answer", [answerBox(DATA.answer)]);
  }
  const list = element("table", {}, [element("tr", {}, ["study", "preset", "designs", "best design", "height [m]", "height is", "report"]
    .map(h => element("th", {text: h})))]);
  for (const s of DATA.studies) {
    const link = element("a", {href: s.report, text: "open"});
    list.appendChild(element("tr", {}, [s.name, s.preset, s.designs, s.best, fmt(s.height_m), s.height_kind]
      .map(c => element("td", {text: String(c)})).concat([element("td", {}, [link])])));
  }
  const summary = DATA.summary_text ? [element("details", {}, [element("summary", {text: "summary.txt"}),
    element("pre", {text: DATA.summary_text})])] : [];
  section("Studies", [tableOf(DATA.facts, null, "facts"), list, ...summary]);
  DATA.comparisons.forEach((pair, k) => {
    section(`${pair.physical} vs ${pair.seed}`, [
      element("div", {class: "answer"}, pair.sentences.map(s => element("p", {text: s}))),
      plotDiv(`compare-${k}`)]);
    const traces = pair.curves.map((curve, c) => ({type: "scatter", mode: "lines+markers", name: curve.name,
      x: curve.ratio, y: curve.height, line: {color: c === 0 ? "#555" : STYLE.joints.hip, dash: c === 0 ? "dash" : "solid"}}));
    Plotly.newPlot(`compare-${k}`, traces, {margin: {t: 30}, legend: {orientation: "h"},
      xaxis: {title: {text: pair.dof === 1 ? "gear ratio" : "hip gear ratio (best knee ratio for each)"}},
      yaxis: {title: {text: "jump height [m]"}}}, PLOT_CONFIG);
  });
}

// ------------------------------------------------------------------ a parameter study

// The optimal ratio(s) with their 1% regions, and the height, against the varied key.
function drawParameterStudy(study, title, id) {
  const C = study.columns, key = study.keys[0], x = C[key];
  section(title, [element("div", {class: "answer"}, study.sentences.map(s => element("p", {text: s}))),
    element("div", {class: "row"}, [plotDiv(`${id}-ratio`, true), plotDiv(`${id}-height`, true)])]);
  const traces = [];
  for (const joint of joints(study.dof)) {
    const colour = STYLE.joints[joint];
    traces.push({type: "scatter", mode: "lines", x: x.concat([...x].reverse()),
      y: C[`${joint}_hi`].concat([...C[`${joint}_lo`]].reverse()), fill: "toself", opacity: 0.2,
      line: {width: 0, color: colour}, name: `${joint}: within 1% of the best height`, hoverinfo: "skip"});
    traces.push({type: "scatter", mode: "lines+markers", x: x, y: C[`${joint}_ratio`],
      line: {color: colour}, name: `${joint}: optimal ratio`});
  }
  const axes = {margin: {t: 20}, legend: {orientation: "h"}, xaxis: {title: {text: key}}};
  Plotly.newPlot(`${id}-ratio`, traces, {...axes, yaxis: {title: {text: "gear ratio"}}}, PLOT_CONFIG);
  Plotly.newPlot(`${id}-height`, [{type: "scatter", mode: "lines+markers", x: x, y: C.height_m,
    marker: {color: C.checked.map(c => c ? "#222" : "red")}, line: {color: "#555"}, name: "optimal height"}],
  {...axes, yaxis: {title: {text: "optimal jump height [m]"}}}, PLOT_CONFIG);
}

// ------------------------------------------------------------------ the default study

function answerBox(lines) {
  return element("div", {class: "answer", id: "answer"},
    lines.map(s => element("p", {class: s.startsWith("    ") ? "indent" : "", text: s.trim()})));
}

function ratiosOf(o) {
  return o.dof === 1 || o.knee_ratio === null ? ratioText(o.hip_ratio.toPrecision(4))
    : `${ratioText(o.hip_ratio.toPrecision(4))} / ${ratioText(o.knee_ratio.toPrecision(4))}`;
}

function regionOf(o) {
  const r = o.one_percent_region;
  const span = s => s && s[0] !== null ? `${fmt(s[0], 2)}–${fmt(s[1], 2)}` : "–";
  return o.dof === 1 ? span(r.hip) : `hip ${span(r.hip)}, knee ${span(r.knee)}`;
}

// The lattice the optimizer solved around its optimum: a curve (1DoF) or a map (2DoF),
// the optimum starred and its 1% region drawn.
function drawOptimumMap(o, id) {
  const L = o.lattice, star = {symbol: "star", size: 16, color: "#c2185b"};
  const traces = [], layout = {margin: {t: 30}, title: {text: o.name}, legend: {orientation: "h", y: -0.4}};
  if (o.dof === 1) {
    if (o.curve) traces.push({type: "scatter", mode: "lines+markers", name: "re-solved around the optimum",
      x: o.curve.ratio, y: o.curve.height_m, line: {color: STYLE.joints.hip}, marker: {size: 5}});
    traces.push({type: "scatter", mode: "markers", name: "lattice (first solves)",
      x: L.map(r => r.hip_ratio), y: L.map(r => r.height_m), marker: {color: "#555", size: 8, symbol: "square"}});
    traces.push({type: "scatter", mode: "markers", name: "optimum", x: [o.hip_ratio], y: [o.height_m], marker: star});
    const r = o.one_percent_region.hip;
    if (r && r[0] !== null) layout.shapes = [{type: "rect", xref: "x", yref: "paper", x0: r[0], x1: r[1], y0: 0, y1: 1,
      fillcolor: STYLE.joints.hip, opacity: 0.15, line: {width: 0}}];
    layout.xaxis = {title: {text: "gear ratio"}};
    layout.yaxis = {title: {text: "jump height [m]"}};
  } else {
    const M = o.region_map;
    if (M) traces.push({type: "contour", x: M.hip, y: M.knee, z: M.knee.map((_, j) => M.hip.map((_, i) => M.height_m[i][j])),
      colorscale: "Viridis", colorbar: {title: {text: "m"}}, name: "re-solved around the optimum",
      contours: {coloring: "heatmap"}});
    traces.push({type: "scatter", mode: "markers", name: "lattice (first solves)",
      x: L.map(r => r.hip_ratio), y: L.map(r => r.knee_ratio),
      marker: {size: 9, symbol: "square", color: "#555"},
      text: L.map(r => `height ${fmt(r.height_m)} m`)});
    if (o.region_contour && o.region_contour.length) {
      const c = o.region_contour;
      traces.push({type: "scatter", mode: "lines", name: "within 1% of the optimum",
        x: c.map(p => p[0]), y: c.map(p => p[1]), line: {color: "#c2185b"}});
    }
    traces.push({type: "scatter", mode: "markers", name: "optimum", x: [o.hip_ratio], y: [o.knee_ratio], marker: star});
    const range = v => { const pad = 0.05 * (Math.max(...v) - Math.min(...v)); return [Math.min(...v) - pad, Math.max(...v) + pad]; };
    layout.xaxis = {title: {text: "hip gear ratio"}, ...(M ? {range: range(M.hip)} : {})};
    layout.yaxis = {title: {text: "knee gear ratio"}, ...(M ? {range: range(M.knee)} : {})};
  }
  Plotly.newPlot(id, traces, layout, PLOT_CONFIG);
}

function drawAnswerRun() {
  section("The answer", [answerBox(DATA.answer)]);
  const rows = DATA.optima.map(o => [o.name, o.convention, `${o.dof}DoF`, ratiosOf(o), fmt(o.height_m, 4),
    regionOf(o), o.checked ? `passed (${pct(o.check_error)} %)` : `FAILED (${pct(o.check_error)} %)`,
    String(o.solves ?? "–"), o.elapsed_s === null ? "–" : `${fmt(o.elapsed_s, 1)} s`]);
  const table = tableOf(rows, ["study", "convention", "leg", "optimal ratio(s)", "height [m]",
    "within 1% of the height", "check (error)", "solves", "time", "report"]);
  [...table.querySelectorAll("tr")].slice(1).forEach((tr, k) => tr.appendChild(element("td", {},
    [element("a", {href: `optima/${DATA.optima[k].name}/report.html`, text: "open"})])));
  section("The optima", [table]);
  const maps = DATA.optima.map((o, k) => plotDiv(`optimum-${k}`, true));
  section("Around each optimum", [element("p", {class: "note",
    text: "Squares: the coarse lattice the optimizer solved before freeing the ratios. Lines (1DoF) and colours (2DoF): designs re-solved around the optimum for its sensitivity. The optimum starred; its 1% region shaded (1DoF) or outlined (2DoF)."}),
    element("div", {class: "row"}, maps)]);
  DATA.optima.forEach((o, k) => drawOptimumMap(o, `optimum-${k}`));
  if (DATA.study) drawParameterStudy(DATA.study, `Parameter study: ${DATA.study.keys[0]} (${DATA.study.preset})`, "study");
  const points = DATA.points.map(p => [p.name, p.knee_ratio === null ? ratioText(p.hip_ratio) : `${ratioText(p.hip_ratio)} / ${ratioText(p.knee_ratio)}`,
    fmt(p.height_m, 4), p.paper_height_m === null ? "–" : fmt(p.paper_height_m, 3),
    p.checked ? "passed" : `FAILED (${pct(p.check_error, 1)} %)`]);
  section("The paper's published points", [tableOf(points, ["study", "design", "height [m]", "the paper [m]", "check"])]);
  section("Run", [tableOf(DATA.facts, null, "facts"), element("details", {}, [
    element("summary", {text: "summary.txt"}), element("pre", {text: DATA.summary_text})])]);
}

// Figures of the run's folder embedded in the page (base64), each with its caption.
function embeddedFigures(figures) {
  return figures.map(f => element("figure", {}, [
    element("img", {src: `data:${f.mime};base64,${f.data}`, alt: f.title, class: "embedded-figure"}),
    element("figcaption", {text: f.title})]));
}

// The sweep's landing figures (task.landing): the input-gear torque against the ratio
// with the failure line, and the height map with the overloaded designs marked.
function drawLanding() {
  const L = DATA.landing;
  if (!L || !L.figures || !L.figures.length) return;
  const limit = L.failure_torque_nm ? `the failure torque ${L.failure_torque_nm.join("/")} N·m (motor side)`
                                    : "no failure torque set";
  const figures = embeddedFigures(L.figures);
  section("Landing", [element("p", {class: "note", text:
    `Touchdown after each design's own jump, on the foot pad, motors passive: the peak torque on ` +
    `each gearbox's input gear against ${limit}. Each design's numbers are in its details below.`}),
    element("div", {class: "row"}, figures)]);
}

// The planar base's figures (leg.base = "planar"): the best design's body and legs in
// stance and flight, and its feet's forces against their friction cones.
function drawPlanar() {
  const P = DATA.planar;
  if (!P || !P.figures || !P.figures.length) return;
  const figures = embeddedFigures(P.figures);
  section("The free body", [element("p", {class: "note", text:
    `The leg on a free planar body (x, z, pitch), its feet on ground of friction ${P.friction} ` +
    `(goal: ${P.goal}). The leg drawings of each design's details below are the joints' own; ` +
    `these figures show the body.`}),
    element("div", {class: "row"}, figures)]);
}

// ------------------------------------------------------------------ start

async function start() {
  if (DATA.kind === "study") {
    drawStudy();
  } else if (DATA.kind === "answer_run") {
    drawAnswerRun();
  } else if (DATA.kind === "parameter_study") {
    document.getElementById("facts").appendChild(tableOf(DATA.facts, null, "facts"));
    drawParameterStudy(DATA.study, "How the optimum moves", "study");
  } else {
    drawAnswer();
    if (DATA.dof === 1 || new Set(T.knee_ratio).size <= 1) drawCurve(); else drawMap();
    drawLanding();
    drawPlanar();
    drawDetailSections();
    drawParameters(DATA.facts);
    const blocks = [await decodeSeries(DATA.series), await decodeSeries(DATA.touchdown_series),
      await decodeSeries(DATA.pose_series)].filter(Boolean);
    designSeries = blocks.length ? index => Object.assign({}, ...blocks.map(block => block(index))) : null;
    if (DATA.best !== null) selectDesign(DATA.best);
  }
  document.body.dataset.ready = "true";  // for tests and screenshots
}

start();
