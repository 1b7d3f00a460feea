// The Playful web view: plain JavaScript, no build step. Everything comes from the server's
// WebSocket feed: "hello", "tree" (an SVG drawn as `playful graph` draws it), "state" (at the
// time followed: now, or a time scrubbed to) and "timeline".
"use strict";
(function () {
  const token = new URLSearchParams(location.search).get("token") || "";
  const $ = (id) => document.getElementById(id);
  const LANE = 14, LABEL = 220;
  let ws = null, hello = null, palette = {}, ids = {}, nodes = {}, byPath = {}, edges = [];
  let state = null, timeline = null, seek = null, collapsed = new Set(), lastStatus = {};
  let dragging = false;

  function send(message) { if (ws && ws.readyState === 1) ws.send(JSON.stringify(message)); }
  function text(el, value) { el.textContent = value; }
  function fmt(t) { return (t === null || t === undefined) ? "" : Number(t).toFixed(2); }
  function short(value) {
    const s = JSON.stringify(value);
    return s === undefined ? "" : (s.length > 160 ? s.slice(0, 157) + "…" : s);
  }

  function connect() {
    const scheme = location.protocol === "https:" ? "wss" : "ws";
    ws = new WebSocket(`${scheme}://${location.host}/ws?token=${encodeURIComponent(token)}`);
    ws.onmessage = (event) => receive(JSON.parse(event.data));
    ws.onclose = () => { text($("mode"), "disconnected"); $("mode").className = "badge"; };
    ws.onopen = () => askTimeline();
  }

  function receive(m) {
    if (m.type === "hello") onHello(m);
    else if (m.type === "tree") onTree(m);
    else if (m.type === "state") onState(m);
    else if (m.type === "timeline") { timeline = m; drawLanes(); }
    else if (m.type === "error") text($("message"), m.message);
    else if (m.type === "ack") text($("message"), "");
    else if (m.type === "found") onFound(m);
  }

  function onHello(m) {
    hello = m; palette = m.palette;
    text($("script"), m.script || "");
    $("controls").hidden = !m.commands;
    $("push-form").hidden = !m.commands;
    $("camera-box").hidden = !m.camera;
  }

  // ---------------------------------------------------------------- the tree
  function onTree(m) {
    ids = m.ids; nodes = m.nodes; byPath = {}; edges = []; lastStatus = {};
    collapsed = new Set(m.collapsed || []);
    $("tree").replaceChildren(...drawing(m.svg));
    const svg = $("tree").querySelector("svg");
    if (svg) { svg.removeAttribute("width"); svg.removeAttribute("height"); svg.style.width = svgWidth(svg); }
    for (const g of $("tree").querySelectorAll("g.node")) {
      const title = g.querySelector("title");
      const path = title ? ids[title.textContent] : undefined;
      if (path === undefined) continue;
      g.dataset.path = path;
      const info = nodes[path];
      g.classList.add(info.kind);
      byPath[path] = g;
      for (const a of g.querySelectorAll("a")) { a.removeAttribute("xlink:title"); a.removeAttribute("title"); }
      g.addEventListener("mousemove", (e) => showInfo(path, e));
      g.addEventListener("mouseleave", () => { $("info").hidden = true; });
      if (info.kind === "composite" && (info.children > 0 || m.hidden[path])) {
        g.addEventListener("click", () => toggle(path));
      }
    }
    for (const g of $("tree").querySelectorAll("g.edge")) {
      const title = g.querySelector("title");
      if (!title) continue;
      const parts = title.textContent.split("->");
      const target = ids[(parts[1] || "").trim()];
      if (target !== undefined) edges.push([g, target]);
    }
    if (state) paint(state);
    focusPending();
  }

  // The SVG as nodes of this page, parsed as XML (never as HTML), with anything that could
  // run or navigate taken out: scripts, foreign HTML, event handlers, links.
  function drawing(svgText) {
    const doc = new DOMParser().parseFromString(svgText, "image/svg+xml");
    const root = doc.documentElement;
    if (!root || root.nodeName !== "svg") return [];
    for (const el of root.querySelectorAll("script, foreignObject, iframe, object, embed")) el.remove();
    for (const attr of risky(doc)) attr.ownerElement.removeAttributeNode(attr);
    return [document.adoptNode(root)];
  }

  // Every event handler and link attribute, in any case, found by the browser's XPath (one
  // native pass, not a script loop over every attribute of a big tree's picture).
  function risky(doc) {
    const lower = "translate(name(), 'ABCDEFGHIJKLMNOPQRSTUVWXYZ', 'abcdefghijklmnopqrstuvwxyz')";
    const query = `//@*[starts-with(${lower}, 'on') or ${lower} = 'href' or substring(${lower}, string-length(name()) - 4) = ':href']`;
    const found = doc.evaluate(query, doc, null, XPathResult.ORDERED_NODE_SNAPSHOT_TYPE, null), out = [];
    for (let i = 0; i < found.snapshotLength; i++) out.push(found.snapshotItem(i));
    return out;
  }

  function svgWidth(svg) {
    const box = svg.viewBox && svg.viewBox.baseVal;
    return box && box.width ? `${Math.max(box.width, 200)}px` : "100%";
  }

  function toggle(path) {
    if (collapsed.has(path)) collapsed.delete(path); else collapsed.add(path);
    send({type: "collapse", paths: [...collapsed]});
  }

  function look(status, kind) {
    const p = palette;
    if (status === "faulted") return {fill: kind === "leaf" ? "#fff5f5" : "none", stroke: p.red, font: p.red, width: 2};
    if (kind === "leaf") {
      if (status === "running") return {fill: p.blue, stroke: p.dark_blue, font: "#ffffff", width: 2};
      if (status === "blocked") return {fill: p.blocked_fill, stroke: p.orange, font: p.blocked_text, width: 2};
      return {fill: "#ffffff", stroke: p.faded, font: p.faded, width: 1};
    }
    if (kind === "root") return null;
    if (status === "active") return {fill: "none", stroke: "#000000", font: "#000000", width: 2.5, bold: true};
    return {fill: "none", stroke: p.faded, font: p.faded, width: 1};
  }

  function paint(s) {
    for (const path in byPath) {
      const status = s.status[path] || "inactive";
      if (lastStatus[path] === status) continue;
      lastStatus[path] = status;
      const g = byPath[path];
      g.dataset.status = status;
      const l = look(status, nodes[path].kind);
      if (!l) continue;
      for (const shape of g.querySelectorAll("path, polygon, ellipse")) {
        shape.setAttribute("fill", l.fill); shape.setAttribute("stroke", l.stroke);
        shape.setAttribute("stroke-width", l.width);
      }
      for (const t of g.querySelectorAll("text")) {
        t.setAttribute("fill", l.font); t.setAttribute("font-weight", l.bold ? "bold" : "normal");
      }
    }
    for (const [g, target] of edges) {
      const st = s.status[target];
      const lit = st === "running" || st === "active" || st === "blocked";
      g.style.opacity = lit ? "1" : "0.35";
    }
  }

  function showInfo(path, e) {
    if (!state) return;
    const info = nodes[path], lines = [path || "program", `${info.kind}: ${state.status[path] || "inactive"}`];
    if (info.resources.length) lines.push(`resources: ${info.resources.join(", ")}`);
    if (state.priorities[path] !== undefined) lines.push(`priority = ${state.priorities[path]}`);
    if (state.reasons[path]) lines.push(`inactive: ${state.reasons[path]}`);
    if (state.faults && state.faults[path] !== undefined) lines.push(`fault: ${state.faults[path] || "(no message)"}`);
    const b = state.blocked[path];
    if (b) lines.push(`blocked: ${b[0]} (held by ${b[1]})`);
    if (state.states[path]) lines.push(`machine state: ${state.states[path]}`);
    if (info.kind === "composite" && info.children) lines.push(collapsed.has(path) ? "click: expand" : "click: collapse");
    const box = $("info");
    box.textContent = lines.join("\n");
    box.style.left = `${e.clientX + 14}px`; box.style.top = `${e.clientY + 10}px`;
    box.hidden = false;
  }

  // ---------------------------------------------------------------- search
  // The server finds the nodes (collapsed ones too) and the memory keys that match; Enter
  // again goes to the next. A node under collapsed subtrees is opened first, then centred.
  let found = null, foundAt = -1, pendingFocus = null;

  function search(query) {
    if (found && found.query === query) { goToFound(foundAt + 1); return; }
    send({type: "search", query});
  }

  function onFound(m) {
    found = m; foundAt = -1;
    if (!m.nodes.length && !m.keys.length) { text($("found"), "no match"); return; }
    goToFound(0);
  }

  function goToFound(i) {
    const all = found.nodes.length + found.keys.length;
    foundAt = ((i % all) + all) % all;
    text($("found"), `${foundAt + 1} of ${all}${found.nodes.length === 50 ? "+" : ""}`);
    if (foundAt < found.nodes.length) focusNode(found.nodes[foundAt]);
    else focusKey(found.keys[foundAt - found.nodes.length]);
  }

  function focusNode(match) {
    const closed = match.ancestors.filter((a) => collapsed.has(a));
    pendingFocus = match.path;
    if (closed.length) {
      for (const a of closed) collapsed.delete(a);
      send({type: "collapse", paths: [...collapsed]});
    } else focusPending();
  }

  function focusPending() {
    const g = pendingFocus !== null ? byPath[pendingFocus] : undefined;
    if (!g) return;
    pendingFocus = null;
    highlight(g);
    centre($("tree-pane"), g);
  }

  function focusKey(key) {
    const row = [...$("memory").tBodies[0].rows].find((r) => r.dataset.key === key);
    if (!row) return;
    highlight(row);
    row.scrollIntoView({block: "center"});
  }

  function highlight(el) {
    for (const old of document.querySelectorAll(".found")) old.classList.remove("found");
    el.classList.add("found");
  }

  function centre(pane, el) {
    const box = pane.getBoundingClientRect(), r = el.getBoundingClientRect();
    pane.scrollLeft += r.left + r.width / 2 - (box.left + pane.clientWidth / 2);
    pane.scrollTop += r.top + r.height / 2 - (box.top + pane.clientHeight / 2);
  }

  // ---------------------------------------------------------------- the panels
  function onState(s) {
    state = s;
    text($("time"), fmt(s.t));
    text($("tick"), String(s.tick));
    const mode = $("mode");
    if (s.live) { text(mode, s.paused ? "paused" : "live"); mode.className = "badge " + (s.paused ? "paused" : "live"); }
    else { text(mode, hello && hello.live ? "run ended" : "replay"); mode.className = "badge replay"; }
    $("controls").hidden = !(hello && hello.commands && s.live);
    $("push-form").hidden = !(hello && hello.commands && s.live);
    if (!dragging) {
      const scrubber = $("scrubber");
      scrubber.max = String(s.end);
      scrubber.value = String(s.t);
    }
    text($("end"), `/ ${fmt(s.end)} s`);
    if (s.error) text($("message"), s.error);
    ended(s);
    list($("running"), s.running.map((p) => [p, p]));
    text($("running-count"), `(${s.running.length})`);
    list($("blocked"), Object.keys(s.blocked).sort().map((p) => [p, `${p} waits for ${s.blocked[p][0]} (held by ${s.blocked[p][1]})`]));
    list($("machines"), Object.keys(s.states).sort().map((p) => [p, `${p || "program"}: ${s.states[p]}`]));
    rows($("resources"), Object.keys(s.holders).sort().map((r) => [r, s.holders[r] || "—"]));
    memory(s);
    const pictured = s.camera !== null && s.camera !== undefined && hello && hello.camera;
    $("camera-box").hidden = !pictured;  // a robot without a head camera: no empty box
    if (pictured && s.follow) {
      const img = $("camera");
      if (img.dataset.version !== String(s.camera)) {
        img.dataset.version = String(s.camera);
        img.src = `camera.jpg?token=${encodeURIComponent(token)}&v=${s.camera}`;
      }
      text($("camera-name"), s.camera_name ? `(${s.camera_name})` : "");
    }
    paint(s);
    drawLanes();
    debugPanel(s);
  }

  // A live run that has ended: the page (and the server) stay up with its replay.
  function ended(s) {
    const over = Boolean(hello && hello.live && !s.live && s.finished);
    const note = $("ended");
    note.hidden = !over;
    if (over) text(note, `The run has ended (at ${fmt(s.end)} s); this page keeps showing its replay until the server stops.`);
  }

  // The panels are built from elements with their text set as text (never parsed as HTML),
  // and rebuilt only when what they show changes.
  function el(tag, value, attributes) {
    const node = document.createElement(tag);
    if (value !== undefined && value !== null) node.textContent = value;
    for (const name in attributes || {}) node.setAttribute(name, attributes[name]);
    return node;
  }

  const shownIn = new WeakMap();  // element -> what it shows, as JSON

  function changed(host, items) {
    const signature = JSON.stringify(items);
    if (shownIn.get(host) === signature) return false;
    shownIn.set(host, signature);
    return true;
  }

  function list(ul, items) {
    if (changed(ul, items)) ul.replaceChildren(...items.map(([path, label]) => el("li", label, {"data-path": path})));
  }

  function rows(table, items) {
    const body = table.tBodies[0];
    if (changed(body, items)) body.replaceChildren(...items.map((cells) => row(cells.map((c) => el("td", c)))));
  }

  function row(cells, attributes) {
    const tr = el("tr", null, attributes);
    tr.append(...cells);
    return tr;
  }

  function memory(s) {
    // Rows are rebuilt only when keys or schemes change (a button under the pointer stays put);
    // the ages are written into them at every update. Each scheme is shown whole: a short
    // line, and its every field when opened.
    const live = Boolean(hello && hello.commands && s.live);
    const body = $("memory").tBodies[0];
    if (changed(body, [live, s.memory.map((m) => [m.key, m.scheme])])) {
      const open = new Set([...body.querySelectorAll("details[open]")].map((d) => d.dataset.key));
      body.replaceChildren(...s.memory.map((m) => memoryRow(m, live, open.has(m.key))));
    }
    const ages = body.querySelectorAll("td.age");
    s.memory.forEach((m, i) => { if (ages[i]) ages[i].textContent = m.age === null ? "" : fmt(m.age); });
    text($("memory-count"), `(${s.memory.length})`);
  }

  function memoryRow(m, live, open) {
    const attrs = el("td", null, {class: "attrs"});
    if (m.scheme !== null) {
      const details = el("details", null, {"data-key": m.key});
      details.open = open;
      details.append(el("summary", short(m.scheme)), el("pre", JSON.stringify(m.scheme, null, 2)));
      attrs.append(details);
    }
    const action = el("td");
    if (live) action.append(el("button", "delete", {class: "delete", "data-key": m.key}));
    return row([el("td", m.type), el("td", m.id), attrs, el("td", null, {class: "age"}), action], {"data-key": m.key});
  }

  // ---------------------------------------------------------------- the timeline
  // The canvas sticks to the top of #lanes-scroll and the spacer after it makes the scrolled
  // height that of every lane: the canvas draws the lanes scrolled to, under a time axis.
  // The server sends the lanes asked for (those shown, and a margin) of the span shown: the
  // whole run, or a window zoomed to (Ctrl + wheel, the buttons; Shift + wheel pans).
  let view = null, asked = null;
  const AXIS = 20, MARGIN = 60, MIN_SPAN = 0.02;

  function laneWidth() { return Math.max(200, $("lanes-scroll").clientWidth - LABEL - 8); }

  function shownSpan() {
    if (view) return view;
    if (!timeline) return {t0: 0, t1: 1};
    if (!timeline.follow) return {t0: 0, t1: Math.max(timeline.end, 1e-6)};  // the window left, not yet answered
    return {t0: timeline.t0, t1: Math.max(timeline.t1, timeline.t0 + 1e-6)};
  }

  function visibleLanes() {
    const scroll = $("lanes-scroll");
    const first = Math.max(0, Math.floor(scroll.scrollTop / LANE));
    return {first, count: Math.ceil(Math.max(0, scroll.clientHeight - AXIS) / LANE) + 1};
  }

  function askTimeline() {
    const {first, count} = visibleLanes();
    const from = Math.max(0, first - MARGIN);
    asked = {first: from, count: count + 2 * MARGIN};
    const message = {type: "timeline", width: laneWidth(), first: asked.first, count: asked.count};
    if (view) { message.t0 = view.t0; message.t1 = view.t1; }
    send(message);
  }

  function askIfNeeded() {
    const {first, count} = visibleLanes();
    const total = timeline ? timeline.paths.length : 0;
    if (!asked || first < asked.first || Math.min(first + count, total) > asked.first + asked.count) askTimeline();
  }

  function sizeCanvas(canvas, width, height) {
    const ratio = window.devicePixelRatio || 1;
    if (canvas.width !== Math.round(width * ratio) || canvas.height !== Math.round(height * ratio)) {
      canvas.width = Math.round(width * ratio); canvas.height = Math.round(height * ratio);
      canvas.style.width = `${width}px`; canvas.style.height = `${height}px`;
    }
    const ctx = canvas.getContext("2d");
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.clearRect(0, 0, width, height);
    return ctx;
  }

  function drawLanes() {
    if (!timeline) return;
    const scroll = $("lanes-scroll"), canvas = $("lanes");
    const width = scroll.clientWidth, height = scroll.clientHeight;
    const paths = timeline.paths;
    $("lanes-spacer").style.height = `${Math.max(0, AXIS + paths.length * LANE + 4 - height)}px`;
    const ctx = sizeCanvas(canvas, width, height);
    const {t0, t1} = shownSpan(), span = width - LABEL - 8;
    const x = (t) => LABEL + (t - t0) / (t1 - t0) * span;
    const {first, count} = visibleLanes();
    const last = Math.min(paths.length, first + count);
    drawLaneRows(ctx, x, first, last, width, height);
    drawMarks(ctx, x, height);
    if (state) { ctx.fillStyle = "#c53030"; ctx.fillRect(x(state.t), 0, 1.5, height); }
    const step = drawAxis(ctx, t0, t1, x, width);
    canvas.setAttribute("aria-label", `timeline from ${fmt(t0)} to ${fmt(t1)} s, a tick every ${step} s; ` +
      `lanes ${Math.min(first + 1, last)} to ${last} of ${paths.length}`);
    canvas.dataset.step = String(step);
    canvas.dataset.lanes = String(paths.length);
    canvas.dataset.firstLane = String(first); canvas.dataset.lastLane = String(last - 1);
    canvas.dataset.t0 = String(t0); canvas.dataset.t1 = String(t1);
    askIfNeeded();
  }

  function drawLaneRows(ctx, x, first, last, width, height) {
    const scroll = $("lanes-scroll"), byLane = {};
    timeline.lanes.forEach((lane) => { byLane[lane.path] = lane; });
    ctx.save();
    ctx.beginPath(); ctx.rect(0, AXIS, width, height - AXIS); ctx.clip();
    ctx.font = "11px monospace"; ctx.textBaseline = "middle";
    for (let i = first; i < last; i++) {
      const path = timeline.paths[i], y = AXIS + i * LANE - scroll.scrollTop;
      if (i % 2) { ctx.fillStyle = "#f4f6f9"; ctx.fillRect(0, y, width, LANE); }
      ctx.fillStyle = "#444";
      ctx.fillText(path.length > 32 ? "…" + path.slice(-31) : path, 4, y + LANE / 2);
      const lane = byLane[path];
      if (!lane) continue;  // asked for, not here yet
      ctx.fillStyle = palette.orange || "#dd8a1e";
      for (const [a, b] of lane.blocked) ctx.fillRect(x(a), y + 3, Math.max(1, x(b) - x(a)), LANE - 6);
      ctx.fillStyle = palette.blue || "#2b6cb0";
      for (const [a, b] of lane.running) ctx.fillRect(x(a), y + 2, Math.max(1, x(b) - x(a)), LANE - 4);
    }
    ctx.restore();
  }

  function drawMarks(ctx, x, height) {
    for (const m of timeline.marks) {
      ctx.fillStyle = m.ev === "fault" ? (palette.red || "red") : m.ev === "command" ? "#805ad5"
        : m.ev === "break" ? "#c53030" : (palette.green || "green");
      ctx.fillRect(x(m.t) - 1, AXIS - 6, 2, 6);
    }
  }

  // A time axis with a tick at every round step (1, 2 or 5 times a power of ten) that leaves
  // room for its label.
  function drawAxis(ctx, t0, t1, x, width) {
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, width, AXIS - 6);
    ctx.fillStyle = "#666"; ctx.strokeStyle = "#999";
    ctx.font = "11px Helvetica, Arial, sans-serif"; ctx.textBaseline = "middle";
    ctx.fillText(view ? "zoomed (s)" : "time (s)", 4, 7);
    const step = niceStep((t1 - t0) / Math.max(1, (width - LABEL - 8) / 80));
    const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    ctx.beginPath();
    for (let t = Math.ceil(t0 / step - 1e-9) * step; t <= t1 + step * 1e-6; t += step) {
      const px = Math.round(x(t)) + 0.5;
      ctx.moveTo(px, AXIS - 8); ctx.lineTo(px, AXIS);
      const label = t.toFixed(digits), w = ctx.measureText(label).width;
      ctx.fillText(label, Math.min(Math.max(px - w / 2, LABEL), width - w - 2), 7);
    }
    ctx.moveTo(LABEL, AXIS - 0.5); ctx.lineTo(width - 8, AXIS - 0.5);
    ctx.stroke();
    return step;
  }

  function niceStep(raw) {
    const power = 10 ** Math.floor(Math.log10(Math.max(raw, 1e-9)));
    for (const m of [1, 2, 5]) if (m * power >= raw) return m * power;
    return 10 * power;
  }

  function timeAt(clientX) {
    const rect = $("lanes").getBoundingClientRect(), span = rect.width - LABEL - 8;
    const {t0, t1} = shownSpan();
    return t0 + (clientX - rect.left - LABEL) / span * (t1 - t0);
  }

  function runEnd() { return timeline ? Math.max(timeline.end, 1e-3) : 1; }

  // Zoom by ``factor`` (under 1: in) keeping time ``at`` where it is; the whole run: follow.
  function zoomTimeline(factor, at) {
    const {t0, t1} = shownSpan(), end = runEnd();
    const span = Math.min(Math.max((t1 - t0) * factor, MIN_SPAN), end);
    if (span >= end - 1e-9) { setView(null); return; }
    const from = Math.min(Math.max(at - (at - t0) * (span / (t1 - t0)), 0), end - span);
    setView({t0: from, t1: from + span});
  }

  function panTimeline(fraction) {
    if (!view) return;
    const span = view.t1 - view.t0, from = Math.min(Math.max(view.t0 + fraction * span, 0), runEnd() - span);
    setView({t0: from, t1: from + span});
  }

  function setView(window) {
    view = window;
    askTimeline();
    drawLanes();
  }

  function wireTimeline() {
    $("lanes").addEventListener("click", (e) => {
      if (!timeline || e.clientX - $("lanes").getBoundingClientRect().left < LABEL) return;
      const t = timeAt(e.clientX);
      if (t >= 0) seekTo(Math.min(t, runEnd()));
    });
    $("lanes-scroll").addEventListener("scroll", drawLanes);
    $("lanes-scroll").addEventListener("wheel", (e) => {
      if (e.ctrlKey || e.metaKey) {
        e.preventDefault();
        zoomTimeline(e.deltaY > 0 ? 1.25 : 0.8, timeAt(e.clientX));
      } else if (view && (e.shiftKey || Math.abs(e.deltaX) > Math.abs(e.deltaY))) {
        e.preventDefault();
        panTimeline((e.shiftKey ? e.deltaY : e.deltaX) > 0 ? 0.1 : -0.1);
      }
    }, {passive: false});
    const centre = () => { const {t0, t1} = shownSpan(); return state ? state.t : (t0 + t1) / 2; };
    $("zoom-in").onclick = () => zoomTimeline(0.5, centre());
    $("zoom-out").onclick = () => zoomTimeline(2, centre());
    $("zoom-all").onclick = () => setView(null);
    window.addEventListener("resize", () => { askTimeline(); drawLanes(); });
  }

  function seekTo(t) {
    seek = t;
    send({type: "seek", t: t});
  }

  // ---------------------------------------------------------------- controls
  function wire() {
    $("pause").onclick = () => send({type: "command", command: "pause"});
    $("step").onclick = () => send({type: "command", command: "step"});
    $("resume").onclick = () => send({type: "command", command: "resume"});
    $("follow").onclick = () => { seek = null; send({type: "seek", t: null}); };
    $("expand").onclick = () => send({type: "collapse", paths: []});
    $("search-form").addEventListener("submit", (e) => { e.preventDefault(); search($("search").value); });
    const scrubber = $("scrubber");
    scrubber.addEventListener("input", () => { dragging = true; seekTo(parseFloat(scrubber.value)); });
    scrubber.addEventListener("change", () => { dragging = false; seekTo(parseFloat(scrubber.value)); });
    $("seek-time").addEventListener("change", () => {
      const t = parseFloat($("seek-time").value);
      if (!isNaN(t)) seekTo(t);
    });
    wireTimeline();
    $("push-form").addEventListener("submit", (e) => {
      e.preventDefault();
      let attributes = {};
      const raw = $("push-attrs").value.trim();
      if (raw) {
        try { attributes = JSON.parse(raw); } catch (err) { text($("message"), `attributes: ${err.message}`); return; }
      }
      send({type: "command", command: "push", scheme_type: $("push-type").value.trim(), id: $("push-id").value.trim(), attributes});
    });
    $("memory").addEventListener("click", (e) => {
      const key = e.target && e.target.dataset ? e.target.dataset.key : null;
      if (key && e.target.classList.contains("delete")) send({type: "command", command: "delete", key});
    });
  }

  // ---------------------------------------------------------------- breakpoints and forced values
  // The page sends "break" / "unbreak" ({path, on} or, for push and delete, {key, on}) and
  // "force" / "release" ({path, evaluation or clause, value or fault}); the state says why
  // the run is paused ("break"), the break traced at the tick shown ("traced_break", a
  // replay's too) and what is set ("breakpoints", "forced").
  function debugPanel(s) {
    const live = !!(hello && hello.commands && s.live);
    $("debug").hidden = !live;
    // The break a live run is paused at, else one traced at the tick shown (a replay's).
    const banner = $("break-banner"), b = s.break || s.traced_break;
    banner.hidden = !b;
    if (b) {
      const where = b.where ? ` (${b.where})` : "", more = b.more ? ` and ${b.more} more` : "";
      const name = b.path !== undefined ? b.path : b.key;
      text(banner, s.break ? `Paused at a break: ${name} ${b.on} at t = ${fmt(b.t)} s${where}${more}`
        : `Break at t = ${fmt(b.t)} s: ${name} ${b.on}${where}${more}`);
    }
    if (!live) return;
    list($("breakpoints"), (s.breakpoints || []).map((p) => [p.path !== undefined ? p.path : p.key, breakLabel(p)]));
    for (const [li, p] of zip($("breakpoints").children, s.breakpoints || [])) addButton(li, "clear", {type: "command", command: "unbreak", ...p});
    list($("forced"), (s.forced || []).map((f) => [f.path, forceLabel(f)]));
    for (const [li, f] of zip($("forced").children, s.forced || [])) {
      const target = {path: f.path};
      if (f.evaluation !== undefined) target.evaluation = f.evaluation; else target.clause = f.clause;
      addButton(li, "release", {type: "command", command: "release", ...target});
    }
  }

  function breakLabel(p) { return `${p.path !== undefined ? p.path : p.key} : ${p.on}`; }
  function forceLabel(f) {
    const what = f.evaluation !== undefined ? f.evaluation : f.clause;
    return `${f.path} ${what} = ${f.fault !== undefined ? "fault: " + f.fault : JSON.stringify(f.value)}`;
  }
  function zip(a, b) { return [...a].map((x, i) => [x, b[i]]).filter(([, y]) => y !== undefined); }
  function addButton(li, label, message) {
    if (li.querySelector("button")) return;
    const button = document.createElement("button");
    button.type = "button"; text(button, label);
    button.addEventListener("click", () => send(message));
    li.appendChild(button);
  }

  function forcedValue(raw) {
    const t = raw.trim();
    if (/^fault\s*:/i.test(t)) return {fault: t.replace(/^fault\s*:\s*/i, "") || "forced fault"};
    if (t === "true" || t === "false") return {value: t === "true"};
    const n = Number(t);
    return t !== "" && !isNaN(n) ? {value: n} : null;
  }

  function wireDebug() {
    $("break-form").addEventListener("submit", (e) => {
      e.preventDefault();
      const on = $("break-on").value, target = $("break-target").value.trim();
      const keyed = on === "push" || on === "delete";
      send({type: "command", command: "break", on, [keyed ? "key" : "path"]: target});
    });
    $("force-form").addEventListener("submit", (e) => {
      e.preventDefault();
      const what = $("force-what").value.trim(), value = forcedValue($("force-value").value);
      if (!value) { text($("message"), "force: true, false, a number, or fault: message"); return; }
      const clause = /^(whenever|(priority|switch)#[0-9]+)$/.test(what);
      send({type: "command", command: "force", path: $("force-path").value.trim() || "**",
            [clause ? "clause" : "evaluation"]: what, ...value});
    });
    // A right-click on a node (or a memory row) fills the breakpoint's target in.
    $("tree").addEventListener("contextmenu", (e) => {
      const g = e.target && e.target.closest ? e.target.closest("g.node") : null;
      if (!g || g.dataset.path === undefined || $("debug").hidden) return;
      e.preventDefault();
      $("break-target").value = g.dataset.path;
      $("force-path").value = g.dataset.path;
      const info = nodes[g.dataset.path];
      $("break-on").value = info && info.state ? "enter" : "start";
    });
    $("memory").addEventListener("contextmenu", (e) => {
      const row = e.target && e.target.closest ? e.target.closest("tr[data-key]") : null;
      if (!row || $("debug").hidden) return;
      e.preventDefault();
      $("break-target").value = row.dataset.key;
      $("break-on").value = "push";
    });
  }

  wire();
  wireDebug();
  connect();
})();
