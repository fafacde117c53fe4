// Lookout dashboard page: reads the state pushed by /events (or polled from /api/state) and
// draws it. Everything here is read-only; the token, when the page was opened with one, is
// passed on with every request.
"use strict";
(function () {
  const token = new URLSearchParams(location.search).get("token");
  function url(path, params) {
    const q = new URLSearchParams(params || {});
    if (token) q.set("token", token);
    const s = q.toString();
    return s ? path + "?" + s : path;
  }
  const $ = (id) => document.getElementById(id);
  const fmt = (v, digits) => (v === null || v === undefined || !isFinite(v)) ? "–" : Number(v).toFixed(digits);
  const deg = (rad) => fmt(rad * 180 / Math.PI, 0) + "°";
  function duration(s) {
    if (s === null || s === undefined || !isFinite(s)) return "–";
    const m = Math.floor(s / 60);
    return m + ":" + String(Math.floor(s % 60)).padStart(2, "0") + " (" + fmt(s, 1) + " s)";
  }
  function setText(id, text) { const e = $(id); if (e.textContent !== text) e.textContent = text; }

  let state = null;
  const mapImage = new Image();
  let mapImageSeq = -1;
  const frameImage = new Image();
  let frameSeqLoading = -1, frameSeqShown = -1;
  mapImage.onload = () => drawMap();
  frameImage.onload = () => { frameSeqShown = frameSeqLoading; drawCamera(); };

  // ---- map -------------------------------------------------------------------------------
  function worldBounds(s) {
    let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    const grow = (x, y, m) => {
      lo = [Math.min(lo[0], x - m), Math.min(lo[1], y - m)];
      hi = [Math.max(hi[0], x + m), Math.max(hi[1], y + m)];
    };
    if (s.map) {
      grow(s.map.origin[0], s.map.origin[1], 0);
      grow(s.map.origin[0] + s.map.width * s.map.resolution,
           s.map.origin[1] + s.map.height * s.map.resolution, 0);
    }
    if (s.graph) for (const n of s.graph.nodes) grow(n.x, n.y, 1.0);
    if (s.robot && s.robot.x !== null) grow(s.robot.x, s.robot.y, 1.0);
    for (const r of fleetRobots(s)) if (r.base && r.base.x !== null) grow(r.base.x, r.base.y, 1.0);
    if (!isFinite(lo[0])) return null;
    return { lo, hi };
  }

  // The robots of a fleet (issue 27), none for a single robot.
  function fleetRobots(s) { return s.fleet ? s.fleet.robots : []; }

  function viewFov(s) {
    // The planner's views are at the widest zoom; until the head's state gives that field of
    // view, a view is drawn as a narrow wedge (its direction only).
    if (s.ptz && s.ptz.widest_horizontal_fov) return s.ptz.widest_horizontal_fov;
    return 4 * Math.PI / 180;
  }

  function drawMap() {
    const canvas = $("map"), ctx = canvas.getContext("2d");
    const w = canvas.clientWidth || 640;
    const h = Math.round(w * 0.875);
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#f8f9fa";
    ctx.fillRect(0, 0, w, h);
    const s = state;
    if (!s) return;
    const b = worldBounds(s);
    if (!b) {
      ctx.fillStyle = "#52606d";
      ctx.font = "14px sans-serif";
      ctx.fillText("waiting for /map and /nav_graph…", 16, 24);
      return;
    }
    const pad = 10;
    const scale = Math.min((w - 2 * pad) / (b.hi[0] - b.lo[0]), (h - 2 * pad) / (b.hi[1] - b.lo[1]));
    const ox = pad + ((w - 2 * pad) - scale * (b.hi[0] - b.lo[0])) / 2;
    const oy = pad + ((h - 2 * pad) - scale * (b.hi[1] - b.lo[1])) / 2;
    const X = (x) => ox + (x - b.lo[0]) * scale;
    const Y = (y) => h - oy - (y - b.lo[1]) * scale;

    if (s.map && mapImage.complete && mapImage.naturalWidth > 0 && mapImageSeq === s.map.seq) {
      // Row 0 of the grid is at the origin (the bottom): draw in world coordinates, y up.
      ctx.save();
      ctx.imageSmoothingEnabled = false;
      ctx.setTransform(scale, 0, 0, -scale, X(0), Y(0));
      ctx.drawImage(mapImage, s.map.origin[0], s.map.origin[1],
                    s.map.width * s.map.resolution, s.map.height * s.map.resolution);
      ctx.restore();
    }
    const nodes = new Map();
    if (s.graph) for (const n of s.graph.nodes) nodes.set(n.id, n);

    // Planned views: wedges at their node, nearer for views that tilt down.
    if (s.plan) {
      const half = viewFov(s) / 2;
      const colors = {
        pending: ["#4dabf740", "#1971c2"], current: ["#ff922bb0", "#d9480f"],
        done: ["#69db7c70", "#2b8a3e"], dropped: ["#dee2e640", "#868e96"],
      };
      const order = { dropped: 0, pending: 1, done: 2, current: 3 };
      const views = [...s.plan.views].sort((a, c) => order[a.state] - order[c.state]);
      for (const v of views) {
        const n = nodes.get(v.node);
        if (!n) continue;
        const r = (v.tilt < -0.1 ? 0.45 : v.tilt > 0.1 ? 0.95 : 0.7) * scale;
        const [fill, line] = colors[v.state] || colors.pending;
        ctx.beginPath();
        ctx.moveTo(X(n.x), Y(n.y));
        // Canvas angles run clockwise (y down): negate the map's counter-clockwise pan.
        ctx.arc(X(n.x), Y(n.y), r, -(v.pan + half), -(v.pan - half));
        ctx.closePath();
        ctx.fillStyle = fill;
        ctx.fill();
        ctx.strokeStyle = line;
        ctx.lineWidth = 1;
        ctx.setLineDash(v.state === "dropped" ? [3, 3] : []);
        ctx.stroke();
      }
      ctx.setLineDash([]);
    }
    // Navigation graph.
    if (s.graph) {
      ctx.strokeStyle = "#868e96";
      ctx.lineWidth = 1.5;
      for (const [a, c] of s.graph.edges) {
        const na = nodes.get(a), nc = nodes.get(c);
        if (!na || !nc) continue;
        ctx.beginPath();
        ctx.moveTo(X(na.x), Y(na.y));
        ctx.lineTo(X(nc.x), Y(nc.y));
        ctx.stroke();
      }
      ctx.font = "11px sans-serif";
      for (const n of s.graph.nodes) {
        ctx.fillStyle = n.door ? "#f08c00" : "#343a40";
        if (n.door) ctx.fillRect(X(n.x) - 5, Y(n.y) - 5, 10, 10);
        else { ctx.beginPath(); ctx.arc(X(n.x), Y(n.y), 5, 0, 2 * Math.PI); ctx.fill(); }
        ctx.fillStyle = "#212529";
        ctx.fillText(String(n.id), X(n.x) + 7, Y(n.y) - 6);
      }
    }
    // Path driven.
    if (s.path && s.path.length > 1) {
      ctx.strokeStyle = "#e03131";
      ctx.lineWidth = 2.5;
      ctx.beginPath();
      s.path.forEach(([x, y], i) => (i ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
      ctx.stroke();
    }
    // Found objects.
    ctx.font = "12px sans-serif";
    for (const f of s.found) {
      const [x, y] = f.position;
      if (x === null || y === null) continue;
      ctx.fillStyle = "#ae3ec9";
      ctx.beginPath();
      ctx.arc(X(x), Y(y), 6, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillStyle = "#5f3dc4";
      ctx.fillText(f.object, X(x) + 8, Y(y) + 4);
    }
    // Robot: body, heading, camera direction.
    if (s.robot && s.robot.x !== null) {
      const rx = X(s.robot.x), ry = Y(s.robot.y), th = s.robot.theta || 0;
      if (s.ptz && s.ptz.pan !== null) {
        const a = th + s.ptz.pan, half = (s.ptz.horizontal_fov || 0.8) / 2, r = 1.2 * scale;
        ctx.beginPath();
        ctx.moveTo(rx, ry);
        ctx.arc(rx, ry, r, -(a + half), -(a - half));
        ctx.closePath();
        ctx.fillStyle = "#fab00540";
        ctx.fill();
      }
      ctx.fillStyle = "#1c7ed6";
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(rx, ry, Math.max(6, 0.2 * scale), 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(rx, ry);
      ctx.lineTo(rx + Math.cos(th) * Math.max(12, 0.35 * scale), ry - Math.sin(th) * Math.max(12, 0.35 * scale));
      ctx.stroke();
    }
    // The robots of a fleet, each in its colour: path, what it found, body and heading; a lost
    // robot is drawn hollow.
    for (const r of fleetRobots(s)) {
      if (r.path.length > 1) {
        ctx.strokeStyle = r.color;
        ctx.lineWidth = 2.5;
        ctx.beginPath();
        r.path.forEach(([x, y], i) => (i ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
        ctx.stroke();
      }
      ctx.font = "12px sans-serif";
      for (const f of r.found) {
        const [x, y] = f.position;
        if (x === null || y === null) continue;
        ctx.fillStyle = r.color;
        ctx.fillRect(X(x) - 5, Y(y) - 5, 10, 10);
        ctx.fillText(f.object, X(x) + 8, Y(y) + 4);
      }
      if (r.base && r.base.x !== null) {
        const rx = X(r.base.x), ry = Y(r.base.y), th = r.base.theta || 0;
        ctx.fillStyle = r.state === "live" ? r.color : "#fff";
        ctx.strokeStyle = r.color;
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.arc(rx, ry, Math.max(6, 0.2 * scale), 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
        ctx.beginPath();
        ctx.moveTo(rx, ry);
        ctx.lineTo(rx + Math.cos(th) * Math.max(12, 0.35 * scale), ry - Math.sin(th) * Math.max(12, 0.35 * scale));
        ctx.stroke();
        ctx.fillStyle = "#212529";
        ctx.fillText(r.name, rx + 9, ry + 14);
      }
    }
    // Scale bar: one metre.
    ctx.fillStyle = "#212529";
    ctx.fillRect(12, h - 14, scale, 3);
    ctx.font = "11px sans-serif";
    ctx.fillText("1 m", 12, h - 18);
  }

  // ---- camera ----------------------------------------------------------------------------
  function drawCamera() {
    const canvas = $("camera"), ctx = canvas.getContext("2d");
    const s = state;
    const f = s && s.frame;
    const fw = (f && f.width) || 320, fh = (f && f.height) || 240;
    const w = 2 * fw, h = 2 * fh;
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    ctx.fillStyle = "#222";
    ctx.fillRect(0, 0, w, h);
    if (!f || frameSeqShown < 0 || !frameImage.complete || frameImage.naturalWidth === 0) {
      ctx.fillStyle = "#adb5bd";
      ctx.font = "20px sans-serif";
      ctx.fillText("waiting for /camera/image_raw…", 16, 24);
      return;
    }
    ctx.drawImage(frameImage, 0, 0, w, h);
    canvas.dataset.frameSeq = String(frameSeqShown);
    const d = s.frame_detections;
    const k = w / fw;
    ctx.lineWidth = 3;
    ctx.font = "16px sans-serif";
    if (d) {
      ctx.setLineDash([6, 4]);
      ctx.strokeStyle = "#22b8cf";
      for (const z of d.zoom_windows) {
        ctx.strokeRect(z.x * k, z.y * k, z.width * k, z.height * k);
        ctx.fillStyle = "#22b8cf";
        ctx.fillText("×" + fmt(z.magnification, 1) + " " + z.objects.join(", "), z.x * k + 3, (z.y + z.height) * k - 4);
      }
      ctx.setLineDash([]);
      ctx.strokeStyle = "#fcc419";
      for (const hy of d.hypotheses) {
        ctx.strokeRect(hy.x * k, hy.y * k, hy.width * k, hy.height * k);
        const label = hy.object + (hy.distance !== null && hy.distance > 0 ? " " + fmt(hy.distance, 1) + " m" : "");
        ctx.fillStyle = "#000a";
        ctx.fillRect(hy.x * k, Math.max(0, hy.y * k - 20), ctx.measureText(label).width + 6, 20);
        ctx.fillStyle = "#fcc419";
        ctx.fillText(label, hy.x * k + 3, Math.max(16, hy.y * k - 4));
      }
    }
    let caption = "frame " + f.seq;
    if (s.ptz) caption += " · pan " + deg(s.ptz.pan) + ", tilt " + deg(s.ptz.tilt) + ", zoom ×" + fmt(s.ptz.zoom, 1);
    if (d) caption += " · view " + d.view + ", " + d.step + " step: " + d.hypotheses.length +
      " hypotheses, " + d.zoom_windows.length + " zoom windows";
    setText("camera-caption", caption);
  }

  // ---- status and found table ------------------------------------------------------------
  function drawStatus() {
    const s = state, st = s.status;
    const badge = $("search-state");
    const name = st ? st.state : "no status yet";
    badge.textContent = name;
    badge.className = "badge " + name.replace(/ /g, "-");
    setText("st-request", s.request_id === null ? "–" : String(s.request_id));
    setText("st-room", st && st.room >= 0 ? String(st.room) : "–");
    setText("st-node", st && st.node >= 0 ? String(st.node) : (s.robot && s.robot.node >= 0 ? String(s.robot.node) : "–"));
    setText("st-view", st && st.state === "looking" ? String(st.view) : "–");
    const p = s.plan;
    let views = st ? st.views_done + " of " + st.views_total + " planned" : "–";
    if (p) views += " · shown: " + p.views_done + " done, " + p.views_pending + " to do, " + p.views_dropped + " dropped";
    setText("st-views", views);
    setText("st-left", st ? (st.objects_left.length ? st.objects_left.join(", ") : "none") : "–");
    setText("st-images", st ? st.images + " / " + st.zooms : "–");
    const rt = st ? st.robot_time : (s.robot ? s.robot.robot_time : null);
    setText("st-robot-time", duration(rt));
    setText("st-message", st ? st.message || "–" :
      "none yet: no search has reported its status");
    let headline = "";
    if (st) headline = "room " + (st.room >= 0 ? st.room : "–") + ", node " + (st.node >= 0 ? st.node : "–") +
      (st.state === "looking" ? ", view " + st.view : "") + " · " + st.objects_left.length + " object(s) left · robot time " + fmt(rt, 0) + " s";
    setText("headline", headline);
    if (s.map) setText("map-caption", s.map.width + "×" + s.map.height + " cells of " + fmt(s.map.resolution, 2) + " m" +
      (p ? " · plan revision " + p.revision + " (" + p.planner + "), " + p.views.length + " views" : ""));
  }

  function drawFound() {
    const body = $("found-table").tBodies[0];
    const rows = state.found.map((f) => [
      f.object, fmt(f.position[0], 2), fmt(f.position[1], 2), fmt(f.position[2], 2), fmt(f.distance, 2),
      f.distance_method, f.matched_features + " / " + f.training_features, f.node + " / " + f.view,
      fmt(f.robot_time, 1) + " s"]);
    const key = JSON.stringify(rows);
    if (body.dataset.key === key) return;
    body.dataset.key = key;
    body.replaceChildren(...rows.map((r) => {
      const tr = document.createElement("tr");
      tr.dataset.object = r[0];
      for (const c of r) { const td = document.createElement("td"); td.textContent = c; tr.appendChild(td); }
      return tr;
    }));
    const st = state.status;
    const wanted = st ? st.objects_found.length + st.objects_left.length : null;
    setText("found-count", state.found.length + (wanted ? " of " + wanted : ""));
  }

  function drawFleet() {
    const robots = fleetRobots(state);
    $("fleet-panel").hidden = robots.length === 0;
    const body = $("fleet-table").tBodies[0];
    const rows = robots.map((r) => [
      r.name, r.state, r.search_state, r.searching >= 0 ? String(r.searching) : "–",
      r.rooms.join(", ") || "–", r.rooms_done.join(", ") || "–",
      r.found.map((f) => f.object).join(", ") || "–", fmt(r.robot_time, 0) + " s", r.color]);
    const key = JSON.stringify(rows);
    if (body.dataset.key === key) return;
    body.dataset.key = key;
    body.replaceChildren(...rows.map((r) => {
      const tr = document.createElement("tr");
      tr.dataset.robot = r[0];
      tr.dataset.state = r[1];
      r.slice(0, -1).forEach((c, i) => {
        const td = document.createElement("td");
        td.textContent = c;
        if (i === 0) td.style.color = r[r.length - 1];
        tr.appendChild(td);
      });
      return tr;
    }));
    const f = state.fleet;
    setText("fleet-caption", f && f.leader ? "leader " + f.leader + ", share " + f.revision : "");
  }

  function apply(s) {
    state = s;
    document.body.dataset.version = String(s.version);
    if (s.map && s.map.image && s.map.seq !== mapImageSeq) {
      mapImageSeq = s.map.seq;
      mapImage.src = url(s.map.image, { seq: s.map.seq });
    }
    if (s.frame && s.frame.seq !== frameSeqLoading) {
      frameSeqLoading = s.frame.seq;
      frameImage.src = url(s.frame.image, { seq: s.frame.seq });
    }
    drawStatus();
    drawFound();
    drawFleet();
    drawMap();
    drawCamera();
  }

  // ---- live updates: server-sent events, with polling while they are down ----------------
  let live = false;
  function connect() {
    const es = new EventSource(url("events"));
    es.addEventListener("state", (e) => {
      live = true;
      setText("connection", "live");
      $("connection").className = "badge live";
      try { apply(JSON.parse(e.data)); } catch (err) { console.error("bad state", err); }
    });
    es.onerror = () => {
      live = false;
      setText("connection", "reconnecting");
      $("connection").className = "badge off";
    };
  }
  async function poll() {
    if (!live) {
      try {
        const r = await fetch(url("api/state"), { cache: "no-store" });
        if (r.ok) apply(await r.json());
      } catch (err) { /* the server is away; try again */ }
    }
    setTimeout(poll, 1000);
  }
  window.addEventListener("resize", () => { if (state) { drawMap(); drawCamera(); } });
  connect();
  poll();
})();
