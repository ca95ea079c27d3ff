// The cyborg dashboard: one websocket, a snapshot then deltas, drawn as SVG. No build step.
// The same page serves `cyborg replay`: then the snapshot carries `replay` and every move of
// the time slider asks the server for the snapshot of that moment.
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";
const params = new URLSearchParams(location.search);
const TOKEN = params.get("token");
// the websocket's secret, written into the page by the server: another site's page cannot read it
const SECRET = (document.querySelector('meta[name="cyborg-secret"]') || {}).content || "";
const ACK = params.get("ack") === "1"; // the latency benchmark asks the page to confirm
const MAX_LOG = 300, MAX_PAD = 2000, PLOT_SAMPLES = 600, MAX_DECISIONS = 200;
const LEVELS = { info: 0, warning: 1, error: 2 };
const KIND_ORDER = ["transition", "event", "command", "emotion", "base", "dropped"];

let S = null;            // the model: the last snapshot with every delta applied
let ws = null;
let backoff = 250;
let dirty = new Set();
let frameQueued = false;
let pendingAcks = [];
let graphLoaded = "";
let selected = "";       // the state whose details are open
let collapsed = new Set();  // compound states drawn as one node (double-click a cluster)
let viewLoaded = "";     // the collapsed set whose SVG is shown
const logFilter = { hidden: new Set(), node: "", level: "info" };

const $ = (id) => document.getElementById(id);

function el(tag, attrs = {}, text = "") {
  const node = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text) node.textContent = text;
  return node;
}

function fmt(x) { return (x >= 0 ? "+" : "") + Number(x).toFixed(2); }
function clock(t) {
  if (t == null) return "";
  const d = new Date(t * 1000);
  return d.toTimeString().slice(0, 8);
}
function duration(s) {
  if (s == null || !isFinite(s)) return "–";
  s = Math.max(0, s);
  if (s < 60) return s.toFixed(1) + " s";
  const m = Math.floor(s / 60);
  return m < 60 ? `${m} min ${Math.round(s % 60)} s` : `${Math.floor(m / 60)} h ${m % 60} min`;
}
function now() { return S ? (S.now ?? (S.clock && S.clock.now) ?? 0) : 0; }
function replaying() { return !!(S && S.replay); }

// -- connection ---------------------------------------------------------------
function wsUrl() {
  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  const base = new URL("ws", location.href.split("?")[0].replace(/[^/]*$/, ""));
  let url = proto + "//" + base.host + base.pathname;
  return url;
}

function setStatus(kind, text) {
  const s = $("status");
  s.className = "status " + kind;
  s.textContent = text;
  // without a connection nothing the page shows is current and no control would reach the robot
  const offline = kind === "lost" || kind === "connecting";
  document.body.classList.toggle("offline", offline);
  syncControls();
}

function syncControls() {
  const off = document.body.classList.contains("offline") || replaying();
  document.querySelectorAll(".control, .control button, .control select, #valid-events button")
    .forEach((c) => { if ("disabled" in c) c.disabled = off; });
}

function connect() {
  setStatus("connecting", "connecting…");
  ws = new WebSocket(wsUrl());
  ws.onopen = () => {
    ws.send(JSON.stringify({ cmd: "auth", token: SECRET }));  // first message: the secret
    backoff = 250;
    setStatus("open", "live");
  };
  ws.onmessage = (ev) => onMessage(JSON.parse(ev.data));
  ws.onclose = (ev) => {
    if (ev.code === 4401) { setStatus("lost", "token required"); return; }
    setStatus("lost", "connection lost, retrying…");
    setTimeout(connect, backoff);
    backoff = Math.min(backoff * 2, 5000);
  };
  ws.onerror = () => {};
}

let requestId = 0;
function send(cmd) {
  if (!ws || ws.readyState !== WebSocket.OPEN) { showReply(false, "not connected"); return; }
  cmd.id = ++requestId;
  ws.send(JSON.stringify(cmd));
}

function showReply(ok, text) {
  const r = $("reply");
  r.className = "reply" + (ok ? "" : " bad");
  r.textContent = text;
}

// -- the model ----------------------------------------------------------------
function onMessage(msg) {
  if (msg.type === "snapshot") {
    S = msg.data;
    ["header", "graph", "highlight", "stats", "pad", "space", "map", "decisions", "log", "utterances", "controls", "clock", "replay"]
      .forEach((k) => dirty.add(k));
    seekInFlight = false;
  } else if (msg.type === "delta" && S) {
    if (msg.now != null) { S.now = msg.now; dirty.add("clock"); }
    for (const [kind, data] of msg.items) apply(kind, data, msg.seq);
  } else if (msg.type === "reply") {
    if (msg.ok === false || !replaying()) showReply(msg.ok, msg.ok ? msg.done : msg.error);
    if (behaviourRequests.delete(msg.id)) {
      const r = $("behaviour-reply");
      r.className = "reply" + (msg.ok ? "" : " bad");
      r.textContent = msg.ok ? msg.done : msg.error;
    }
    return;
  }
  schedule();
}

function push(list, item, max) { list.push(item); if (list.length > max) list.splice(0, list.length - max); }

function apply(kind, data, seq) {
  switch (kind) {
    case "state": S.state = data; dirty.add("header"); dirty.add("controls");
      if (ACK) pendingAcks.push({ seq: seq, state: data.current }); break;
    case "highlight": S.highlight = data; dirty.add("highlight"); break;
    case "behaviour": S.graph = data.graph; S.states = data.states; fillStatePickers(); dirty.add("graph"); dirty.add("controls"); break;
    case "transition": push(S.transitions, data, MAX_LOG); break;
    case "state_stats": S.state_stats = Object.assign(S.state_stats || {}, data); dirty.add("stats"); break;
    case "log": push(S.log, data, MAX_LOG); dirty.add("log"); break;
    case "emotion": S.emotion = data; dirty.add("header"); dirty.add("space"); break;
    case "pad": push(S.pad_history, data, MAX_PAD); dirty.add("pad"); dirty.add("space"); break;
    case "emotions_enabled": S.emotions_enabled = data; dirty.add("header"); break;
    case "decision": push(S.decisions, data, MAX_DECISIONS);
      if (data && data.chosen) S.last_choice = data;
      dirty.add("decisions"); break;
    case "utterance": push(S.utterances, data, MAX_LOG); dirty.add("utterances"); break;
    case "utterance_status": {
      const u = S.utterances.find((e) => e.id === data.id);
      if (u) u.status = data.status;
      dirty.add("utterances"); break;
    }
    case "clock": S.clock = data; S.now = data.now; dirty.add("clock"); break;
    case "pose": S.pose = data; dirty.add("robot"); break;
    case "trail": push(S.trail, data, 2000); dirty.add("trail"); break;
    case "route": S.route = data; dirty.add("route"); break;
    case "goal": S.goal = data; dirty.add("route"); break;
    case "path_state": S.path_state = data; dirty.add("header"); dirty.add("route"); break;
    case "base_goal": S.base_goal = data; dirty.add("route"); break;
  }
}

function schedule() {
  if (frameQueued) return;
  frameQueued = true;
  requestAnimationFrame(render);
}

function render() {
  frameQueued = false;
  if (!S) return;
  const d = dirty; dirty = new Set();
  try {
    if (d.has("header")) renderHeader();
    if (d.has("clock") || d.has("header")) renderClock();
    if (d.has("replay")) renderReplay();
    if (d.has("graph")) renderGraph();
    if (d.has("graph") || d.has("highlight") || d.has("stats")) renderHighlight();
    if (selected && (d.has("graph") || d.has("stats") || d.has("clock") || d.has("highlight") || d.has("route") || d.has("robot"))) renderDetails();
    if (d.has("controls")) renderControls();
    if (d.has("pad")) renderPadPlot();
    if (d.has("space")) renderPadSpace();
    if (d.has("map")) renderMap();
    if (d.has("map") || d.has("trail")) renderTrail();
    if (d.has("map") || d.has("route") || d.has("trail")) renderRoute();
    if (d.has("map") || d.has("robot")) renderRobot();
    if (d.has("map") || d.has("robot") || d.has("route")) renderBaseFeedback();
    if (d.has("decisions")) renderDecisions();
    if (d.has("log")) renderEventLog();
    if (d.has("utterances")) renderUtterances();
  } catch (err) {
    console.error(err);
    showReply(false, "display error: " + err.message);
  }
  if (pendingAcks.length && ws && ws.readyState === WebSocket.OPEN) {
    for (const a of pendingAcks) ws.send(JSON.stringify({ cmd: "ack", seq: a.seq, state: a.state, t: Date.now() / 1000 }));
  }
  pendingAcks = [];
}

// -- header, clock and controls -------------------------------------------------
function renderHeader() {
  $("previous-state").textContent = S.state.previous || "–";
  $("last-event").textContent = S.state.event || "–";
  $("current-state").textContent = S.state.current || "–";
  $("current-emotion").textContent = S.emotion.current || "–";
  const pad = S.emotion.pad || [0, 0, 0];
  $("current-pad").textContent = `(${fmt(pad[0])}, ${fmt(pad[1])}, ${fmt(pad[2])})`;
  // a replay shows the recorded switch; a log from before it was recorded cannot know it
  const unknown = replaying() ? "not recorded" : "?";
  $("emotions-enabled").textContent = S.emotions_enabled == null ? unknown : (S.emotions_enabled ? "on" : "off");
  $("path-state").textContent = S.path_state || "";
}

function renderClock() {
  const c = S.clock || {};
  const t = now();
  let text = t ? clock(t) : "–";
  if (!replaying() && c.controllable) {
    text += c.paused ? (c.step_left > 0 ? "  stepping" : "  paused") : "  " + (c.speed == null ? "max" : c.speed + "x");
  }
  $("sim-clock").textContent = text;
  // simulated time (embedded, or ROS /clock) or the wall clock (ROS without sim time); a
  // replay shows the recorded run's clock
  $("clock-label").textContent = replaying() ? "recorded clock" :
    c.simulated === false ? "wall clock" : c.simulated ? "sim clock" : "clock";
  const box = $("clock-controls");
  box.hidden = replaying() || !c.controllable;
  if (!box.hidden) {
    // over ROS the clock process takes a speed (0 holds it); stepping needs the embedded loop
    const ros = c.kind === "ros";
    $("clock-step").hidden = $("clock-step-size").hidden = ros;
    $("clock-speed").querySelector("option[value=max]").hidden = ros;
    $("clock-pause").textContent = c.paused ? "Resume" : "Pause";
    $("clock-pause").dataset.paused = c.paused ? "1" : "0";
    const speed = c.speed == null ? "max" : String(c.speed);
    const sel = $("clock-speed");
    if (ros) {
      // a measured speed is not one of the choices: show it, keep the choices
      $("sim-clock").textContent = `${clock(t)}  ${c.paused ? "held" : "~" + c.speed + "x"}`;
    } else if (![...sel.options].some((o) => o.value === speed)) {
      const o = document.createElement("option"); o.value = speed; o.textContent = speed + "x"; sel.append(o);
    }
    if (!ros && document.activeElement !== sel) sel.value = speed;
  }
}

function renderControls() {
  const list = $("event-names");
  if (list.childElementCount !== (S.events || []).length) {
    list.replaceChildren(...(S.events || []).map((e) => { const o = document.createElement("option"); o.value = e; return o; }));
  }
  const sel = $("emotion-select");
  if (sel.childElementCount !== S.emotion_names.length) {
    sel.replaceChildren(...S.emotion_names.map((e) => { const o = document.createElement("option"); o.value = e; o.textContent = e; return o; }));
  }
  const chips = $("valid-events");
  chips.replaceChildren(...(S.state.valid || []).map((e) => {
    const b = document.createElement("button");
    b.type = "button"; b.textContent = e; b.dataset.event = e;
    b.onclick = () => send({ cmd: "event", name: e });
    return b;
  }));
  syncControls();
}

const behaviourRequests = new Set();  // ids of behaviour commands: their replies go to the panel

function sendBehaviour(action) {
  const cmd = { cmd: "behaviour", action: action };
  if (action !== "undo") {
    cmd.text = $("fragment-text").value;
    cmd.name = $("fragment-name").value.trim() || "fragment.yaml";
    const goTo = $("fragment-go-to").value.trim();
    if (goTo) cmd.go_to = goTo;
  }
  send(cmd);
  if (cmd.id) behaviourRequests.add(cmd.id);
}

// The picking editor keeps its fragment as a model and writes it, as YAML, into the text box.
const fragmentModel = { extend: {}, states: {} };
const NAME = /^[a-z][a-z0-9_]{0,127}$/;

function fragmentYaml() {
  const flow = (o) => "{" + Object.entries(o).map(([k, v]) => k + ": " + v).join(", ") + "}";
  const lines = ["version: 1"];
  if (Object.keys(fragmentModel.extend).length) {
    lines.push("extend:");
    for (const [state, ext] of Object.entries(fragmentModel.extend)) lines.push("  " + state + ":", "    transitions: " + flow(ext));
  }
  if (Object.keys(fragmentModel.states).length) {
    lines.push("states:");
    for (const [name, st] of Object.entries(fragmentModel.states)) {
      lines.push("  " + name + ":");
      if (st.action) lines.push("    action: " + st.action);
      if (st.speaker) lines.push("    resources: {speaker: " + st.speaker + "}");
      lines.push("    transitions: " + flow(st.transitions));
    }
  }
  return lines.join("\n") + "\n";
}

function stateNames() {
  const names = Object.keys((S && S.states) || {});
  return names.concat(Object.keys(fragmentModel.states).filter((n) => !names.includes(n)));
}

function fillStatePickers() {
  for (const id of ["edit-from", "edit-to"]) {
    const sel = $(id), keep = sel.value;
    sel.replaceChildren(...stateNames().map((n) => { const o = document.createElement("option"); o.value = o.textContent = n; return o; }));
    if (stateNames().includes(keep)) sel.value = keep;
  }
}

function editorReply(ok, text) {
  const r = $("behaviour-reply");
  r.className = "reply" + (ok ? "" : " bad");
  r.textContent = text;
}

function wireEditor() {
  $("behaviour-editor").addEventListener("toggle", fillStatePickers);
  $("edit-add-transition").onclick = () => {
    const from = $("edit-from").value, to = $("edit-to").value, ev = $("edit-event").value.trim();
    if (!NAME.test(ev)) { editorReply(false, "the event must be a name: lower case letters, digits and _"); return; }
    if (fragmentModel.states[from]) fragmentModel.states[from].transitions[ev] = to;
    else (fragmentModel.extend[from] = fragmentModel.extend[from] || {})[ev] = to;
    $("fragment-text").value = fragmentYaml();
    editorReply(true, "added " + from + " --" + ev + "--> " + to + " to the fragment: Check, then Apply");
  };
  $("edit-remove-transition").onclick = () => {
    const from = $("edit-from").value, ev = $("edit-event").value.trim();
    if (!confirm("Remove " + from + " --" + ev + "--> from the running behaviour?")) return;
    const cmd = { cmd: "behaviour", action: "remove", state: from, event: ev };
    send(cmd);
    if (cmd.id) behaviourRequests.add(cmd.id);
  };
  $("edit-add-state").onclick = () => {
    const name = $("edit-state-name").value.trim();
    if (!NAME.test(name)) { editorReply(false, "the state's name must be lower case letters, digits and _"); return; }
    const transitions = {};
    for (const part of $("edit-state-transitions").value.split(",")) {
      const [ev, to] = part.split(":").map((x) => x.trim());
      if (ev && to) transitions[ev] = to;
    }
    fragmentModel.states[name] = {
      action: $("edit-state-action").value.trim(), speaker: $("edit-state-speaker").value.trim(), transitions: transitions,
    };
    $("fragment-text").value = fragmentYaml();
    fillStatePickers();
    editorReply(true, "added the state " + name + " to the fragment: add a transition into it, Check, then Apply");
  };
  $("behaviour-download").href = "behaviour.yaml" + (TOKEN ? "?token=" + encodeURIComponent(TOKEN) : "");
}

function wireBehaviour() {
  wireEditor();
  $("behaviour-check").onclick = () => sendBehaviour("check");
  $("behaviour-apply").onclick = () => sendBehaviour("apply");
  $("behaviour-undo").onclick = () => sendBehaviour("undo");
  $("fragment-file").onchange = async () => {
    const file = $("fragment-file").files[0];
    if (!file) return;
    $("fragment-text").value = await file.text();
    $("fragment-name").value = file.name;
  };
  $("fragment-download").onclick = () => {  // the edit is a file the operator keeps
    const link = $("fragment-download");
    const name = $("fragment-name").value.trim() || "fragment.yaml";
    link.download = name;
    link.href = URL.createObjectURL(new Blob([$("fragment-text").value], { type: "text/yaml" }));
  };
}

function wireControls() {
  $("event-form").onsubmit = (ev) => { ev.preventDefault(); send({ cmd: "event", name: $("event-input").value.trim() }); };
  $("speech-form").onsubmit = (ev) => { ev.preventDefault(); send({ cmd: "speech", text: $("speech-input").value }); $("speech-input").value = ""; };
  $("emotion-form").onsubmit = (ev) => { ev.preventDefault(); send({ cmd: "emotion", name: $("emotion-select").value }); };
  $("pad-form").onsubmit = (ev) => {
    ev.preventDefault();
    send({ cmd: "pad", pleasure: $("pad-p").value, arousal: $("pad-a").value, dominance: $("pad-d").value });
  };
  $("emotions-on").onclick = () => send({ cmd: "emotions", on: true });
  $("emotions-off").onclick = () => send({ cmd: "emotions", on: false });
  $("stop-button").onclick = () => send({ cmd: "stop" });
  $("clock-pause").onclick = () => send({ cmd: "clock", action: $("clock-pause").dataset.paused === "1" ? "resume" : "pause" });
  $("clock-step").onclick = () => send({ cmd: "clock", action: "step", seconds: Number($("clock-step-size").value) });
  $("clock-speed").onchange = () => {
    const v = $("clock-speed").value;
    send({ cmd: "clock", action: "speed", speed: v === "max" ? null : Number(v) });
  };
  $("download-svg").href = "graph.svg" + (TOKEN ? "?token=" + encodeURIComponent(TOKEN) : "");
  $("log-node").onchange = () => { logFilter.node = $("log-node").value; renderEventLog(); };
  $("log-level").onchange = () => { logFilter.level = $("log-level").value; renderEventLog(); };
  wireGraph();
  wireBehaviour();
  wireReplay();
  wireMap();
  $("pad-plot").addEventListener("mousemove", padHover);
  $("pad-plot").addEventListener("mouseleave", () => { const g = $("pad-hover"); if (g) g.setAttribute("visibility", "hidden"); });
  const sizes = () => {
    const h = document.querySelector("header").offsetHeight;
    const bar = $("replay-bar");
    document.documentElement.style.setProperty("--header", h + "px");
    document.documentElement.style.setProperty("--top", (h + (bar.hidden ? 0 : bar.offsetHeight)) + "px");
  };
  window.addEventListener("resize", sizes);
  window.addEventListener("resize", fitHeight);
  new ResizeObserver(sizes).observe(document.querySelector("header"));
  new ResizeObserver(sizes).observe($("replay-bar"));
  sizes();
  window.layoutSizes = sizes;
}

// -- behaviour graph: zoom, pan, fit, status colours, details -------------------
let base = null;     // the graph's own viewBox
let view = null;     // what is shown now
let drag = null;

function svgOf() { return $("graph").querySelector("svg"); }

function setView(v) {
  view = v;
  const svg = svgOf();
  if (svg) svg.setAttribute("viewBox", `${v.x} ${v.y} ${v.w} ${v.h}`);
}

function fit() { if (base) setView({ ...base }); }

function zoom(factor, cx, cy) {
  const svg = svgOf();
  if (!svg || !view) return;
  let p = { x: view.x + view.w / 2, y: view.y + view.h / 2 };
  if (cx != null) {
    const m = svg.getScreenCTM();
    if (m) { const q = new DOMPoint(cx, cy).matrixTransform(m.inverse()); p = { x: q.x, y: q.y }; }
  }
  const w = Math.min(Math.max(view.w * factor, base.w / 20), base.w * 4);
  const f = w / view.w;
  setView({ x: p.x - (p.x - view.x) * f, y: p.y - (p.y - view.y) * f, w: view.w * f, h: view.h * f });
}

function wireGraph() {
  const box = $("graph");
  $("graph-fit").onclick = fit;
  wireGraphSize();
  $("graph-zoom-in").onclick = () => zoom(1 / 1.25);
  $("graph-zoom-out").onclick = () => zoom(1.25);
  $("details-close").onclick = () => { selected = ""; showDetails(false); renderHighlight(); };
  box.addEventListener("wheel", (ev) => { ev.preventDefault(); zoom(Math.exp(ev.deltaY * 0.0015), ev.clientX, ev.clientY); }, { passive: false });
  box.addEventListener("pointerdown", (ev) => {
    if (!view || ev.button !== 0) return;
    const svg = svgOf();
    const m = svg && svg.getScreenCTM();
    drag = { x: ev.clientX, y: ev.clientY, view: { ...view }, scale: m ? m.a : 1, target: ev.target, moved: false };
  });
  box.addEventListener("pointermove", (ev) => {
    if (!drag) return;
    const dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
    if (!drag.moved && Math.abs(dx) + Math.abs(dy) > 4) {
      // captured only once it is a drag: a click or double-click keeps its target
      drag.moved = true; box.classList.add("dragging"); box.setPointerCapture(ev.pointerId);
    }
    if (drag.moved) setView({ ...drag.view, x: drag.view.x - dx / drag.scale, y: drag.view.y - dy / drag.scale });
  });
  const end = (ev) => {
    if (!drag) return;
    const d = drag; drag = null;
    box.classList.remove("dragging");
    if (!d.moved && ev.type === "pointerup") {
      const g = stateAt(d.target);
      const name = g ? titleOf(g).replace(/^cluster_/, "") : "";
      // opened a moment later: the details narrow the graph, and the second click of a
      // double-click (collapse) must land where the first did
      clearTimeout(detailsTimer);
      if (name && S && S.states && S.states[name]) detailsTimer = setTimeout(() => openDetails(name), DBLCLICK_MS);
    }
  };
  box.addEventListener("pointerup", end);
  box.addEventListener("dblclick", (ev) => {
    clearTimeout(detailsTimer);
    const g = stateAt(ev.target);
    if (!g || !S) return;
    toggleCollapse(titleOf(g).replace(/^cluster_/, ""));
  });
  box.addEventListener("pointercancel", end);
}

const GRAPH_SIZE_KEY = "cyborg.graph";

function wireGraphSize() {
  // the operator's graph height (dragged) and fold, kept across reloads in this browser
  const panel = $("graph-panel"), body = panel.querySelector(".graph-body"), hide = $("graph-hide");
  let kept = {};
  try { kept = JSON.parse(localStorage.getItem(GRAPH_SIZE_KEY) || "{}") || {}; } catch (e) { kept = {}; }
  const save = () => { try { localStorage.setItem(GRAPH_SIZE_KEY, JSON.stringify(kept)); } catch (e) { /* private mode */ } };
  const fold = (on) => {
    panel.classList.toggle("folded", on);
    hide.textContent = on ? "show" : "hide";
    kept.folded = on;
  };
  if (typeof kept.height === "number" && kept.height >= 120) body.style.height = kept.height + "px";
  fold(!!kept.folded);
  hide.onclick = () => { fold(!panel.classList.contains("folded")); save(); if (!kept.folded) fit(); };
  let last = body.offsetHeight;
  new ResizeObserver(() => {
    const h = body.offsetHeight;
    if (!h || h === last) return;
    last = h;
    if (body.style.height) { kept.height = h; save(); }  // dragged, not the window
  }).observe(body);
}

const DBLCLICK_MS = 280;
let detailsTimer = null;

function stateAt(target) {
  return (target.closest && target.closest("g.node, g.cluster")) || null;
}

function fitHeight() {
  // no taller than the graph needs at the panel's width (a tall screen's rest goes to the
  // panels below); the operator's dragged height wins over this
  const box = $("graph-panel").querySelector(".graph-body");
  if (!base || !box.clientWidth) return;
  const need = Math.ceil((box.clientWidth * base.h) / base.w) + 8;
  document.documentElement.style.setProperty("--graph-fit", need + "px");
}

function renderGraph() {
  const err = $("graph-error");
  if (S.graph.error) {
    err.hidden = false;
    err.textContent = "The behaviour cannot be shown:\n" + S.graph.error;
  } else {
    err.hidden = true;
  }
  if (S.graph.svg && S.graph.svg !== graphLoaded) {
    collapsed = new Set();  // a new behaviour: everything expanded
    loadSvg(S.graph.svg, "");
    graphLoaded = S.graph.svg;
  } else if (!S.graph.svg) {
    $("graph").replaceChildren();
    base = view = null;
  }
}

function loadSvg(text, key) {
  const doc = new DOMParser().parseFromString(text, "image/svg+xml");
  const svg = doc.documentElement;
  svg.removeAttribute("width"); svg.removeAttribute("height");
  svg.setAttribute("preserveAspectRatio", "xMidYMid meet");
  $("graph").replaceChildren(document.importNode(svg, true));
  const vb = svgOf().viewBox.baseVal;
  base = { x: vb.x, y: vb.y, w: vb.width, h: vb.height };
  fitHeight();
  fit();
  viewLoaded = key;
  $("graph").dataset.collapsed = key;
  if (S) renderHighlight();
}

async function setCollapsed(next) {
  collapsed = next;
  const key = [...collapsed].sort().join(",");
  if (!key) { loadSvg(S.graph.svg, ""); return; }
  const url = "graph/view.svg?collapse=" + encodeURIComponent(key) + (TOKEN ? "&token=" + encodeURIComponent(TOKEN) : "");
  const response = await fetch(url);
  if (!response.ok) { showReply(false, await response.text()); return; }
  const text = await response.text();
  if ([...collapsed].sort().join(",") === key) loadSvg(text, key);
}

function toggleCollapse(name) {
  const info = (S.states || {})[name];
  if (!info || info.kind === "leaf") return;
  const next = new Set(collapsed);
  if (next.has(name)) next.delete(name); else next.add(name);
  setCollapsed(next);
}

function shownAs(leaf) {
  // the node that stands for a leaf: its outermost collapsed ancestor, or the leaf
  let shown = leaf, s = (S.states || {})[leaf];
  while (s && s.parent) { if (collapsed.has(s.parent)) shown = s.parent; s = S.states[s.parent]; }
  return shown;
}

function titleOf(g) { const t = g.querySelector(":scope > title"); return t ? t.textContent : ""; }

function statusOf(name, active) {
  if (active.has(name)) return "active";
  const info = (S.states || {})[name];
  if (info && info.kind !== "leaf") {  // a collapsed state: entered or not, by its leaves
    const inside = Object.keys(S.states).filter((k) => S.states[k].kind === "leaf" && shownAs(k) === name);
    return inside.some((k) => ((S.state_stats || {})[k] || {}).entered) ? "visited" : "never";
  }
  const st = (S.state_stats || {})[name];
  if (!st || !st.entered) return "never";
  if (st.outcome === "succeeded" || st.outcome === "aborted" || st.outcome === "preempted") return st.outcome;
  return "preempted";
}

function renderHighlight() {
  const h = S.highlight || { nodes: [], clusters: [], edge: null };
  const root = $("graph");
  const nodes = new Set(h.nodes.map(shownAs)), clusters = new Set(h.clusters);
  root.querySelectorAll("g.node").forEach((g) => {
    const name = titleOf(g);
    g.classList.toggle("active", nodes.has(name));
    g.classList.toggle("selected", name === selected);
    if (S.states && S.states[name]) {
      const status = statusOf(name, nodes);
      for (const k of ["active", "succeeded", "aborted", "preempted", "never", "visited"]) g.classList.toggle("st-" + k, k === status);
      g.dataset.status = status;
    }
  });
  root.querySelectorAll("g.cluster").forEach((g) => g.classList.toggle("active", clusters.has(titleOf(g))));
  // parallel transitions are one edge with a line of text per event: the edge is the last
  // one when any of its lines is the event that fired, and that line is marked `fired`
  root.querySelectorAll("g.edge").forEach((g) => {
    const same = !!h.edge && titleOf(g) === h.edge.title;
    let hit = false;
    g.querySelectorAll("text").forEach((t) => {
      const fired = same && t.textContent === h.edge.label;
      t.classList.toggle("fired", fired);
      hit = hit || fired;
    });
    g.classList.toggle("last", hit);
  });
  root.dataset.active = h.nodes.join(",");
}

function showDetails(on) {
  // the details sit beside the graph, which narrows and refits: they never cover a state
  $("state-details").hidden = !on;
  $("graph-panel").querySelector(".graph-body").classList.toggle("details-open", on);
}

function openDetails(name) {
  selected = name;
  showDetails(true);
  renderDetails();
  renderHighlight();
}

function renderDetails() {
  const info = (S.states || {})[selected];
  if (!info) { showDetails(false); return; }
  const st = (S.state_stats || {})[selected] || { entered: 0, since: null, total: 0, outcome: "", goal: null };
  const active = new Set((S.highlight || {}).nodes || []);
  $("details-name").textContent = selected;
  const toggle = $("details-toggle");
  toggle.hidden = info.kind === "leaf";
  toggle.textContent = collapsed.has(selected) ? "expand" : "collapse";
  toggle.onclick = () => { toggleCollapse(selected); setTimeout(renderDetails, 0); };
  const rows = [["kind", info.kind + (info.parent ? ` in ${info.parent}` : "")], ["description", info.description || "–"]];
  if (info.kind === "leaf") {
    rows.push(["action server", info.action || "none"]);
    const res = Object.entries(info.resources || {}).map(([r, n]) => `${r}: ${n.join(", ")}`);
    rows.push(["resources", res.length ? res.join("; ") : "none"]);
    const l = info.limits || {};
    rows.push(["limits", `server wait ${l.server_timeout ?? "∞"} s, preempt ${l.preempt_timeout ?? "∞"} s, at most ${l.max_duration == null ? "unbounded" : l.max_duration + " s"}`]);
    rows.push(["status", statusOf(selected, active)]);
    rows.push(["times entered", String(st.entered)]);
    const inNow = st.since != null ? now() - st.since : null;
    rows.push(["time in state", inNow != null ? duration(inNow) + " (now)" : "not active"]);
    rows.push(["total time", duration((st.total || 0) + (inNow || 0))]);
    rows.push(["last outcome", st.outcome || "–"]);
    const g = st.goal;
    rows.push(["last goal", g ? `StateMachineGoal(previous_state=${g.previous_state || "''"}, event=${g.event || "''"}, current_state=${g.current_state}, EXECUTE)` : "none sent yet"]);
    if ((info.resources || {}).base) {
      // a state that drives the base: how its goal stands (the base's own report)
      const p = baseProgress();
      rows.push(["base goal", p ? `(${p.goal.x.toFixed(2)}, ${p.goal.y.toFixed(2)})` : "none under way"]);
      rows.push(["distance left", p && p.left != null ? p.left.toFixed(1) + " m" : "–"]);
      rows.push(["base state", S.path_state || "–"]);
    }
    const tr = Object.entries(info.transitions || {}).map(([e, t]) => `${e} → ${t}`);
    rows.push(["transitions", tr.join(", ") || "none"]);
  }
  $("details-list").replaceChildren(...rows.flatMap(([k, v]) => {
    const dt = document.createElement("dt"); dt.textContent = k;
    const dd = document.createElement("dd"); dd.textContent = v; dd.dataset.key = k;
    return [dt, dd];
  }));
}

// -- replay ----------------------------------------------------------------------
let seekInFlight = false, playing = null, replayT = 0;

function seek(t) {
  const r = S.replay;
  replayT = Math.min(Math.max(t, r.start), r.end);
  r.index = -2;  // unknown until the snapshot of that moment arrives
  $("replay-slider").value = String(replayT);
  showReplayTime();
  seekInFlight = true;
  send({ cmd: "seek", t: replayT });
}

function showReplayTime() {
  const r = S.replay;
  $("replay-time").textContent = `${clock(r.epoch + replayT)}  +${duration(replayT - r.start)}`;
}

function renderReplay() {
  const r = S.replay;
  document.body.classList.toggle("replay", !!r);
  $("replay-bar").hidden = !r;
  if (window.layoutSizes) window.layoutSizes();
  if (!r) return;
  setStatus("replay", "replay");
  const slider = $("replay-slider");
  slider.min = String(r.start); slider.max = String(r.end);
  if (!playing && !seekInFlight) { replayT = r.t; slider.value = String(r.t); }
  slider.dataset.t = String(r.t);
  showReplayTime();
  syncControls();
}

function wireReplay() {
  const slider = $("replay-slider");
  slider.addEventListener("input", () => seek(Number(slider.value)));
  // by record, not by time: two transitions often share a millisecond
  const jump = (dir) => {
    const marks = S.replay.transitions || [];
    const at = S.replay.index;
    const m = dir > 0 ? marks.find(([, i]) => i > at) : [...marks].reverse().find(([, i]) => i < at);
    if (!m) return;
    replayT = m[0];
    $("replay-slider").value = String(m[0]);
    showReplayTime();
    seekInFlight = true;
    send({ cmd: "seek", index: m[1] });
  };
  $("replay-next").onclick = () => jump(1);
  $("replay-prev").onclick = () => jump(-1);
  $("replay-play").onclick = () => {
    if (playing) { clearInterval(playing); playing = null; $("replay-play").textContent = "Play"; return; }
    $("replay-play").textContent = "Pause";
    let last = performance.now();
    playing = setInterval(() => {
      const t = performance.now();
      const dt = (t - last) / 1000; last = t;
      if (seekInFlight) { replayT += dt * Number($("replay-speed").value); return; }
      const next = replayT + dt * Number($("replay-speed").value);
      seek(next);
      if (next >= S.replay.end) $("replay-play").click();
    }, 100);
  };
}

// -- PAD ----------------------------------------------------------------------
function renderPadPlot() {
  const svg = $("pad-plot");
  const samples = S.pad_history.slice(-PLOT_SAMPLES);
  svg.dataset.samples = String(S.pad_history.length);
  const W = 400, H = 180;
  // the vertical range follows the data (at least +-0.25) so small moods stay visible
  let top = 0.25;
  for (const s of samples) for (let k = 1; k <= 3; k++) top = Math.max(top, Math.abs(s[k]));
  top = Math.min(1, Math.ceil(top * 1.1 * 20) / 20);
  const yOf = (v) => H / 2 - (v / top) * (H / 2 - 6);
  const parts = [];
  for (const v of [-top, -top / 2, 0, top / 2, top]) {
    parts.push(el("line", { x1: 0, y1: yOf(v), x2: W, y2: yOf(v), stroke: v === 0 ? "#d1d5db" : "#f0f0f0" }));
  }
  parts.push(el("text", { x: 2, y: 10, "font-size": 9, fill: "#9ca3af" }, "+" + top.toFixed(2)));
  parts.push(el("text", { x: 2, y: H - 16, "font-size": 9, fill: "#9ca3af" }, "-" + top.toFixed(2)));
  if (samples.length) {
    const t0 = samples[0][0], t1 = samples[samples.length - 1][0];
    const span = Math.max(t1 - t0, 1e-9);
    const colors = ["#dc2626", "#16a34a", "#2563eb"];
    for (let k = 0; k < 3; k++) {
      const pts = samples.map((s) => {
        const x = samples.length === 1 ? W : ((s[0] - t0) / span) * W;
        return x.toFixed(1) + "," + yOf(s[k + 1]).toFixed(1);
      });
      if (pts.length === 1) pts.unshift("0," + pts[0].split(",")[1]);
      parts.push(el("polyline", { points: pts.join(" "), fill: "none", stroke: colors[k], "stroke-width": 1.6, "vector-effect": "non-scaling-stroke", class: "series" }));
    }
    // the time axis: clock times at the start, the middle and the end
    for (const [frac, anchor] of [[0, "start"], [0.5, "middle"], [1, "end"]]) {
      parts.push(el("line", { x1: frac * W, y1: H - 14, x2: frac * W, y2: H - 10, stroke: "#9ca3af" }));
      parts.push(el("text", { x: frac * W + (frac === 0 ? 2 : frac === 1 ? -2 : 0), y: H - 2, "font-size": 9, fill: "#6b7280", "text-anchor": anchor, class: "tick" }, clock(t0 + frac * span)));
    }
    parts.push(el("text", { x: W - 4, y: 10, "font-size": 9, fill: "#6b7280", "text-anchor": "end" }, `${samples.length} samples over ${duration(span)}`));
    padPlot = { samples, t0, span, W, yOf };
  } else {
    padPlot = null;
  }
  parts.push(el("g", { id: "pad-hover", visibility: "hidden" }));
  svg.replaceChildren(...parts);
}

function renderPadSpace() {
  const svg = $("pad-space");
  const parts = [
    el("rect", { x: -1, y: -1, width: 2, height: 2, fill: "none", stroke: "#d1d5db", "stroke-width": 0.01 }),
    el("line", { x1: -1, y1: 0, x2: 1, y2: 0, stroke: "#e5e7eb", "stroke-width": 0.008 }),
    el("line", { x1: 0, y1: -1, x2: 0, y2: 1, stroke: "#e5e7eb", "stroke-width": 0.008 }),
  ];
  const size = (d) => 0.025 + 0.02 * (d + 1);
  for (const [name, pad] of Object.entries(S.emotion_table || {})) {
    const current = name === S.emotion.current;
    parts.push(el("circle", { cx: pad[0], cy: -pad[1], r: size(pad[2]), fill: current ? "#f59e0b" : "#9ca3af", class: "named" }));
    parts.push(el("text", { x: pad[0] + 0.05, y: -pad[1] + 0.03, "font-size": 0.09, fill: current ? "#b45309" : "#4b5563" }, name));
  }
  parts.push(el("text", { x: 0.03, y: 0.1, "font-size": 0.08, fill: "#9ca3af" }, "neutral"));
  const recent = S.pad_history.slice(-40);
  if (recent.length > 1) {
    parts.push(el("polyline", { points: recent.map((s) => `${s[1]},${-s[2]}`).join(" "), fill: "none", stroke: "#f87171", "stroke-width": 0.01 }));
  }
  const pad = S.emotion.pad || [0, 0, 0];
  parts.push(el("circle", { id: "pad-point", cx: pad[0], cy: -pad[1], r: size(pad[2]) + 0.01, fill: "#dc2626", stroke: "#fff", "stroke-width": 0.01 }));
  parts.push(el("text", { x: -1.1, y: 1.12, "font-size": 0.08, fill: "#374151" }, `D ${fmt(pad[2])}`));
  svg.replaceChildren(...parts);
}

// -- map ----------------------------------------------------------------------
function renderMap() {
  const svg = $("map");
  const m = S.map;
  if (!m) { svg.replaceChildren(el("text", { x: 10, y: 20 }, "no map")); return; }
  const [x0, y0, x1, y1] = m.bounds;
  const pad = 1;
  mapBase = { x: x0 - pad, y: -y1 - pad, w: x1 - x0 + 2 * pad, h: y1 - y0 + 2 * pad };
  if (!mapView) mapView = { ...mapBase };
  setMapView(mapView);
  const parts = [];
  for (const area of m.forbidden_areas) {
    parts.push(el("polygon", { points: area.corners.map(([x, y]) => `${x},${-y}`).join(" "), fill: "rgba(220,38,38,0.18)", stroke: "#dc2626", "stroke-width": 0.05, class: "forbidden" }));
  }
  for (const line of m.forbidden_lines) {
    const [a, b, c, d] = line.segment;
    parts.push(el("line", { x1: a, y1: -b, x2: c, y2: -d, stroke: "#dc2626", "stroke-width": 0.12, "stroke-dasharray": "0.3 0.2" }));
  }
  const walls = m.walls.map(([a, b, c, d]) => `M${a} ${-b}L${c} ${-d}`).join("");
  parts.push(el("path", { d: walls, stroke: "#111827", "stroke-width": 0.1, fill: "none", class: "walls" }));
  if (m.points.length) {
    parts.push(el("path", { d: m.points.map(([x, y]) => `M${x} ${-y}h0.06`).join(""), stroke: "#374151", "stroke-width": 0.06 }));
  }
  for (const g of m.goals) {
    parts.push(el("circle", { cx: g.x, cy: -g.y, r: 0.25, fill: g.type === "Dock" ? "#7c3aed" : "#059669", class: "goal" }));
    parts.push(el("text", { x: g.x + 0.35, y: -g.y + 0.2, "font-size": 0.6, fill: "#065f46" }, g.name));
  }
  parts.push(el("polyline", { id: "trail", fill: "none", stroke: "#9ca3af", "stroke-width": 0.08 }));
  parts.push(el("polyline", { id: "route", fill: "none", stroke: "#2563eb", "stroke-width": 0.12, "stroke-dasharray": "0.4 0.2" }));
  parts.push(el("circle", { id: "goal-marker", r: 0.35, fill: "none", stroke: "#2563eb", "stroke-width": 0.1, visibility: "hidden" }));
  parts.push(el("circle", { id: "pending-marker", r: 0.45, fill: "rgba(245,158,11,0.25)", stroke: "#f59e0b", "stroke-width": 0.1, "stroke-dasharray": "0.2 0.15", visibility: "hidden" }));
  const robot = el("g", { id: "robot", visibility: "hidden" });
  robot.append(el("rect", { x: -0.35, y: -0.25, width: 0.7, height: 0.5, rx: 0.1, fill: "#f59e0b", stroke: "#92400e", "stroke-width": 0.05 }));
  robot.append(el("polygon", { points: "0.1,-0.18 0.45,0 0.1,0.18", fill: "#92400e" }));
  parts.push(robot);
  parts.push(el("g", { id: "scale-bar" }));
  svg.replaceChildren(...parts);
  renderScaleBar();
  renderPending();
}

let mapBase = null, mapView = null;

function setMapView(v) {
  mapView = v;
  $("map").setAttribute("viewBox", `${v.x} ${v.y} ${v.w} ${v.h}`);
  renderScaleBar();
}

function renderScaleBar() {
  // a bar of a round length (1, 2, 5, 10 ... m) about a fifth of the view, bottom left
  const g = $("scale-bar");
  if (!g || !mapView) return;
  const svg = $("map");
  const m = svg.getScreenCTM();
  const perPx = m && m.a ? 1 / m.a : mapView.w / 600;
  const want = 120 * perPx;
  const p10 = Math.pow(10, Math.floor(Math.log10(want)));
  const len = [1, 2, 5, 10].map((k) => k * p10).filter((v) => v <= want).pop() || p10;
  const [vx, vy] = [mapView.x + 14 * perPx, mapView.y + mapView.h - 14 * perPx];
  g.dataset.metres = String(len);
  g.replaceChildren(
    el("line", { x1: vx, y1: vy, x2: vx + len, y2: vy, stroke: "#111827", "stroke-width": 3 * perPx }),
    el("line", { x1: vx, y1: vy - 4 * perPx, x2: vx, y2: vy + 4 * perPx, stroke: "#111827", "stroke-width": 1.5 * perPx }),
    el("line", { x1: vx + len, y1: vy - 4 * perPx, x2: vx + len, y2: vy + 4 * perPx, stroke: "#111827", "stroke-width": 1.5 * perPx }),
    el("text", { x: vx + len / 2, y: vy - 6 * perPx, "font-size": 11 * perPx, "text-anchor": "middle", fill: "#111827" }, `${len} m`),
  );
}

function wireMap() {
  const svg = $("map");
  svg.addEventListener("wheel", (ev) => {
    if (!mapView) return;
    ev.preventDefault();
    const m = svg.getScreenCTM();
    const q = m ? new DOMPoint(ev.clientX, ev.clientY).matrixTransform(m.inverse()) : { x: mapView.x + mapView.w / 2, y: mapView.y + mapView.h / 2 };
    const f = Math.min(Math.max(Math.exp(ev.deltaY * 0.0015), 0.2), 5);
    const w = Math.min(Math.max(mapView.w * f, 2), mapBase.w * 2);
    const k = w / mapView.w;
    setMapView({ x: q.x - (q.x - mapView.x) * k, y: q.y - (q.y - mapView.y) * k, w: mapView.w * k, h: mapView.h * k });
  }, { passive: false });
  let clickTimer = null;
  svg.addEventListener("dblclick", () => { clearTimeout(clickTimer); if (mapBase) setMapView({ ...mapBase }); });
  let drag = null;
  svg.addEventListener("pointerdown", (ev) => {
    if (!mapView || ev.button !== 0) return;
    const m = svg.getScreenCTM();
    drag = { x: ev.clientX, y: ev.clientY, view: { ...mapView }, scale: m ? m.a : 1, moved: false };
    svg.setPointerCapture(ev.pointerId);
  });
  svg.addEventListener("pointermove", (ev) => {
    if (!drag) return;
    if (Math.abs(ev.clientX - drag.x) + Math.abs(ev.clientY - drag.y) > 4) drag.moved = true;
    if (drag.moved) setMapView({ ...drag.view, x: drag.view.x - (ev.clientX - drag.x) / drag.scale, y: drag.view.y - (ev.clientY - drag.y) / drag.scale });
  });
  svg.addEventListener("pointerup", (ev) => {
    const d = drag; drag = null;
    if (!d || d.moved) return;
    // a click, not a drag: handled once it is clear it is not half of a double-click
    const at = { x: ev.clientX, y: ev.clientY };
    clearTimeout(clickTimer);
    clickTimer = setTimeout(() => mapClick(at), DBLCLICK_MS);
  });
  $("map-go").onclick = confirmMapGoal;
  $("map-cancel").onclick = () => { pendingGoal = null; renderPending(); };
  $("map-mode").onchange = () => { pendingGoal = null; renderPending(); };
  $("base-stop").onclick = () => send({ cmd: "base_stop" });
  window.addEventListener("resize", renderScaleBar);
}

// -- the map as a control: a click proposes a goal, Go sends it ---------------------
let pendingGoal = null;  // {kind: "place", name, x, y} or {kind: "base", x, y}
const PLACE_PICK_M = 1.5, PLACE_PICK_PX = 14;

function mapPoint(at) {
  const m = $("map").getScreenCTM();
  if (!m) return null;
  const q = new DOMPoint(at.x, at.y).matrixTransform(m.inverse());
  return { x: q.x, y: -q.y, perPx: 1 / m.a };  // the map's y runs up, the SVG's down
}

function mapClick(at) {
  if (!S || !S.map || replaying() || document.body.classList.contains("offline")) return;
  const p = mapPoint(at);
  if (!p) return;
  if ($("map-mode").value === "base") {
    pendingGoal = { kind: "base", x: p.x, y: p.y };
  } else {
    // the place whose dot is nearest, within a metre and a half or a finger's width
    const reach = Math.max(PLACE_PICK_M, PLACE_PICK_PX * p.perPx);
    let best = null, bestD = Infinity;
    for (const g of S.map.goals) {
      const d = Math.hypot(g.x - p.x, g.y - p.y);
      if (d < bestD) { best = g; bestD = d; }
    }
    if (!best || bestD > reach) {
      pendingGoal = null;
      showReply(false, "no place there: click a place's dot, or choose \"click: base goal\"");
    } else {
      pendingGoal = { kind: "place", name: best.name, x: best.x, y: best.y };
    }
  }
  renderPending();
}

function renderPending() {
  const box = $("map-confirm"), g = pendingGoal;
  box.hidden = !g;
  const marker = $("pending-marker");
  if (marker) {
    marker.setAttribute("visibility", g ? "visible" : "hidden");
    if (g) { marker.setAttribute("cx", g.x); marker.setAttribute("cy", -g.y); }
  }
  if (!g) return;
  $("map-confirm-text").textContent = g.kind === "place"
    ? `Send the robot to ${g.name}? (through the controller: navigation_command)`
    : `Drive the base straight to (${g.x.toFixed(2)}, ${g.y.toFixed(2)})? It bypasses the controller.`;
  syncControls();
}

function confirmMapGoal() {
  const g = pendingGoal;
  if (!g) return;
  if (g.kind === "place") send({ cmd: "go", place: g.name });
  else send({ cmd: "base_goal", x: Number(g.x.toFixed(3)), y: Number(g.y.toFixed(3)) });
  pendingGoal = null;
  renderPending();
}

const DONE_PATH_STATES = new Set(["REACHED_GOAL", "FAILED_PLAN", "FAILED_MOVE", "ABORTED_PATHPLAN", ""]);

function baseProgress() {
  // the goal under way, as far as the page knows: the base's goal, the distance left
  // (along the route when there is one) and the base's path state
  if (!S || !S.goal || DONE_PATH_STATES.has(S.path_state || "")) return null;
  let left = null;
  const route = S.route || [];
  if (route.length >= 2) {
    left = 0;
    for (let i = 1; i < route.length; i++) left += Math.hypot(route[i][0] - route[i - 1][0], route[i][1] - route[i - 1][1]);
  } else if (S.pose) {
    left = Math.hypot(S.goal.x - S.pose.x, S.goal.y - S.pose.y);
  }
  return { goal: S.goal, left, state: S.path_state };
}

function progressText(p) {
  return `to (${p.goal.x.toFixed(1)}, ${p.goal.y.toFixed(1)}): ${p.left == null ? "?" : p.left.toFixed(1) + " m"} left · ${p.state}`;
}

function renderBaseFeedback() {
  const box = $("base-feedback");
  const p = baseProgress();
  const own = S.base_goal;
  let text = p ? progressText(p) : "";
  if (own) text = (text ? text + " · " : "") + `last operator goal: ${own.status}`;
  box.hidden = !text;
  box.textContent = text;
  box.dataset.left = p && p.left != null ? p.left.toFixed(2) : "";
}

function renderTrail() {
  const t = $("trail");
  if (t) t.setAttribute("points", S.trail.map(([x, y]) => `${x},${-y}`).join(" "));
}

function renderRoute() {
  const r = $("route");
  if (r) r.setAttribute("points", (S.route || []).map(([x, y]) => `${x},${-y}`).join(" "));
  const g = $("goal-marker");
  if (g && S.goal && S.route && S.route.length) {
    g.setAttribute("cx", S.goal.x); g.setAttribute("cy", -S.goal.y); g.setAttribute("visibility", "visible");
  } else if (g) {
    g.setAttribute("visibility", "hidden");
  }
}

function renderRobot() {
  const r = $("robot");
  if (!r || !S.pose) return;
  const { x, y, yaw } = S.pose;
  r.setAttribute("transform", `translate(${x},${-y}) rotate(${(-yaw * 180) / Math.PI})`);
  r.setAttribute("visibility", "visible");
  const svg = $("map");
  svg.dataset.x = x.toFixed(3); svg.dataset.y = y.toFixed(3);
}

let padPlot = null;  // what the PAD plot shows, for the hover read-out

function padHover(ev) {
  const svg = $("pad-plot"), g = $("pad-hover");
  if (!padPlot || !g) return;
  const box = svg.getBoundingClientRect();
  const x = ((ev.clientX - box.left) / box.width) * padPlot.W;
  const t = padPlot.t0 + (x / padPlot.W) * padPlot.span;
  let best = padPlot.samples[0];
  for (const s of padPlot.samples) if (Math.abs(s[0] - t) < Math.abs(best[0] - t)) best = s;
  const bx = padPlot.samples.length === 1 ? padPlot.W : ((best[0] - padPlot.t0) / Math.max(padPlot.span, 1e-9)) * padPlot.W;
  const text = `${clock(best[0])}  P ${fmt(best[1])}  A ${fmt(best[2])}  D ${fmt(best[3])}  ${best[4] || ""}`;
  const right = bx > padPlot.W * 0.55;
  g.replaceChildren(
    el("line", { x1: bx, y1: 0, x2: bx, y2: 166, stroke: "#6b7280", "stroke-dasharray": "3 2", "vector-effect": "non-scaling-stroke" }),
    el("rect", { x: right ? bx - 236 : bx + 4, y: 14, width: 232, height: 14, fill: "#fff", stroke: "#d1d5db", "vector-effect": "non-scaling-stroke" }),
    el("text", { x: right ? bx - 232 : bx + 8, y: 25, "font-size": 10, fill: "#111827", id: "pad-hover-text" }, text),
  );
  g.setAttribute("visibility", "visible");
}

// -- decisions and logs -------------------------------------------------------
function cell(tr, text, tag = "td") { const c = document.createElement(tag); c.textContent = text; tr.append(c); }

function decisionBox(dec, count, pinned) {
  const div = document.createElement("div");
  div.className = "decision";
  const head = document.createElement("div");
  const chosen = dec.chosen ? `chose ${dec.chosen}` : "chose nothing";
  const pad = dec.pad || [0, 0, 0];
  if (pinned) { const p = document.createElement("span"); p.className = "pin"; p.textContent = "last choice"; head.append(p); }
  head.append(document.createTextNode(`${clock(dec.stamp)}  in ${dec.state ?? "?"}  ${dec.emotion ?? ""} (${pad.map(fmt).join(", ")}): ${chosen}`));
  if (count > 1) {
    const r = document.createElement("span"); r.className = "repeat"; r.textContent = ` × ${count}`;
    head.append(r);
  }
  const why = document.createElement("div");
  why.className = "why"; why.textContent = (dec.reason || "") + (count > 1 ? `  (since ${clock(dec.first)})` : "");
  div.append(head, why);
  if (dec.chosen && (dec.candidates || []).length) {
    const table = document.createElement("table");
    const hr = document.createElement("tr");
    ["event", "R", "cost", "r_P", "r_A", "r_D", "sat", "verdict"].forEach((h) => cell(hr, h, "th"));
    table.append(hr);
    for (const c of dec.candidates.slice(0, 5)) {
      const tr = document.createElement("tr");
      if (c.verdict === "chosen") tr.className = "chosen";
      const r = c.r || [0, 0, 0];
      cell(tr, c.event); cell(tr, Number(c.R).toFixed(4)); cell(tr, Number(c.cost).toFixed(4));
      r.forEach((v) => cell(tr, Number(v).toFixed(4)));
      cell(tr, Number(c.saturation).toFixed(2)); cell(tr, c.verdict || "");
      table.append(tr);
    }
    div.append(table);
  }
  return div;
}

function renderDecisions() {
  // the same decision again and again ("chose nothing" every 2 s) is one line with a count,
  // and the last decision that chose something stays pinned above the stream
  const groups = [];
  for (const dec of S.decisions) {
    const key = `${dec.chosen || ""}|${dec.state || ""}|${dec.reason || ""}`;
    const last = groups[groups.length - 1];
    if (last && last.key === key && !dec.chosen) { last.count++; last.dec = { ...dec, first: last.dec.first }; }
    else groups.push({ key, count: 1, dec: { ...dec, first: dec.stamp } });
  }
  const pinned = S.last_choice;
  $("last-choice").replaceChildren(...(pinned ? [decisionBox(pinned, 1, true)] : []));
  $("decisions").replaceChildren(...groups.slice(-8).reverse().map((g) => decisionBox(g.dec, g.count, false)));
}

function logEntry(e, label) {
  const li = document.createElement("li");
  li.className = e.kind + (e.level && e.level !== "info" ? " " + e.level : "");
  const t = document.createElement("span"); t.className = "t"; t.textContent = clock(e.t);
  li.append(t);
  if (label) { const l = document.createElement("span"); l.className = "label"; l.textContent = label; li.append(l); }
  li.append(document.createTextNode(e.text));
  return li;
}

function fillLog(ol, items) {
  const atBottom = ol.scrollTop + ol.clientHeight >= ol.scrollHeight - 4;
  ol.replaceChildren(...items);
  if (atBottom) ol.scrollTop = ol.scrollHeight;
}

function renderLogFilters() {
  const kinds = new Set(S.log.map((e) => e.kind));
  const ordered = [...KIND_ORDER.filter((k) => kinds.has(k)), ...[...kinds].filter((k) => !KIND_ORDER.includes(k)).sort()];
  const box = $("log-kinds");
  if (box.dataset.kinds !== ordered.join(",")) {
    box.dataset.kinds = ordered.join(",");
    box.replaceChildren(...ordered.map((k) => {
      const label = document.createElement("label");
      const cb = document.createElement("input");
      cb.type = "checkbox"; cb.checked = !logFilter.hidden.has(k); cb.dataset.kind = k;
      cb.onchange = () => { if (cb.checked) logFilter.hidden.delete(k); else logFilter.hidden.add(k); renderEventLog(); };
      label.append(cb, document.createTextNode(k));
      return label;
    }));
  }
  const nodes = [...new Set(S.log.map((e) => e.node).filter((n) => n))].sort();
  const sel = $("log-node");
  if (sel.dataset.nodes !== nodes.join(",")) {
    sel.dataset.nodes = nodes.join(",");
    const keep = logFilter.node;
    const all = document.createElement("option"); all.value = ""; all.textContent = "every node";
    sel.replaceChildren(all, ...nodes.map((n) => { const o = document.createElement("option"); o.value = n; o.textContent = n; return o; }));
    sel.value = nodes.includes(keep) ? keep : "";
    logFilter.node = sel.value;
  }
}

function renderEventLog() {
  if (!S) return;
  renderLogFilters();
  const least = LEVELS[logFilter.level] || 0;
  const shown = S.log.filter((e) => !logFilter.hidden.has(e.kind) &&
    (!logFilter.node || e.node === logFilter.node) && (LEVELS[e.level] || 0) >= least);
  const ol = $("event-log");
  ol.dataset.total = String(S.log.length);
  fillLog(ol, shown.slice(-150).map((e) => logEntry(e, "")));
}

const UTTERANCE_LABELS = { said: "said", spoken: "spoken", "cut off": "cut off", heard: "heard" };

function renderUtterances() {
  fillLog($("utterances"), S.utterances.slice(-150).map((e) => {
    const status = e.status || (e.kind === "say" ? "said" : e.kind);
    const li = logEntry(e, UTTERANCE_LABELS[status] || status);
    li.classList.add("s-" + status.split(" ")[0]);
    li.dataset.status = status;
    return li;
  }));
}

wireControls();
connect();
