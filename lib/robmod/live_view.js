// The lecture views of robmod.widgets, drawn in the browser: an anywidget module (no build step, no CDN).
//
// The kernel sends a scene once (model "scene"): the kinematics of the arm as generated code (robmod.symbolic,
// CompiledKinematics.script: the same tape as the Python code, from the one DH formula), what to draw and how.
// The view listens to its sliders' models in the browser ("controls"), so a dragged slider redraws here at the
// display's rate, without a round trip to the kernel; the kernel only prints the numbers. A 3-D view turns with
// the left button, zooms with the wheel, and a double click puts the first view back.
//
// A postures view (scene "postures", widgets.target_sliders) draws the inverse kinematics' solutions of a target
// moved by its sliders, one panel each: the kernel solves in closed form ("postures", sent at each move, a moment
// later); meanwhile the browser follows every posture to the slider's target by Newton's method on the same
// generated kinematics, from where it was (the iteration of chapter 03, Sec. 11), so the arms move at the
// display's rate. A posture Newton does not bring within the tolerance is drawn faded until the kernel answers.

const COLORS = { link: "#555555", axis: "#8c8c8c", tip: "#ff7f0e", x: "#d62728", y: "#2ca02c", z: "#1f77b4" };
const SIZE = 440;  // CSS pixels, square
const MARGIN = { left: 52, right: 14, top: 30, bottom: 40 };
const BOX = { left: MARGIN.left, top: MARGIN.top, width: SIZE - MARGIN.left - MARGIN.right, height: SIZE - MARGIN.left - MARGIN.right };

// --- linear algebra of the drawing ---------------------------------------------------------------------------

/** Eigenvalues and unit eigenvectors (columns) of a symmetric matrix A (k × k), by Jacobi rotations. */
export function symmetricEigen(A) {
  const k = A.length, a = A.map((row) => row.slice());
  const V = a.map((_, i) => a.map((_, j) => (i === j ? 1 : 0)));
  for (let sweep = 0; sweep < 60; sweep++) {
    let off = 0;
    for (let i = 0; i < k; i++) for (let j = i + 1; j < k; j++) off += a[i][j] * a[i][j];
    if (off < 1e-30) break;
    for (let p = 0; p < k; p++) {
      for (let r = p + 1; r < k; r++) {
        if (Math.abs(a[p][r]) < 1e-300) continue;
        const theta = (a[r][r] - a[p][p]) / (2 * a[p][r]);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1), s = t * c;
        for (let m = 0; m < k; m++) {  // columns p, r of a, then rows p, r
          const amp = a[m][p], amr = a[m][r];
          a[m][p] = c * amp - s * amr; a[m][r] = s * amp + c * amr;
        }
        for (let m = 0; m < k; m++) {
          const apm = a[p][m], arm = a[r][m];
          a[p][m] = c * apm - s * arm; a[r][m] = s * apm + c * arm;
        }
        for (let m = 0; m < k; m++) {
          const vmp = V[m][p], vmr = V[m][r];
          V[m][p] = c * vmp - s * vmr; V[m][r] = s * vmp + c * vmr;
        }
      }
    }
  }
  return { values: a.map((row, i) => row[i]), vectors: V };
}

/** The drawn ellipse(-oid) of the task rows J (k × n) at scale: directions U (k × k, columns) and semi-axes,
 *  scale σ_i for velocity, scale / σ_i for force, as plot.ellipse_axes (tested); a force axis longer than `cap`
 *  (ten reaches: σ = 0, or nearly) is drawn `cap` long, off the view either way. */
export function ellipseAxes(J, scale, force, cap) {
  const JJt = J.map((r) => J.map((s) => r.reduce((acc, x, j) => acc + x * s[j], 0)));
  const { values, vectors } = symmetricEigen(JJt);
  const top = Math.max(...values.map((v) => Math.abs(v)), 1e-300);
  const lengths = values.map((v) => {
    const sigma = Math.sqrt(Math.max(v, 0));
    if (!force) return scale * sigma;
    return v <= 1e-20 * Math.max(top, 1) ? cap : Math.min(scale / sigma, cap);
  });
  return { U: vectors, lengths };
}

/** x with A x = b (A k × k, rows), by Gaussian elimination with partial pivoting; null when a pivot vanishes. */
export function solveLinear(A, b) {
  const k = b.length, M = A.map((row, i) => [...row, b[i]]);
  const scale = Math.max(...A.flat().map(Math.abs)) || 1;
  for (let c = 0; c < k; c++) {
    let r = c;
    for (let i = c + 1; i < k; i++) if (Math.abs(M[i][c]) > Math.abs(M[r][c])) r = i;
    if (Math.abs(M[r][c]) <= 1e-12 * scale) return null;
    [M[c], M[r]] = [M[r], M[c]];
    for (let i = c + 1; i < k; i++) {
      const f = M[i][c] / M[c][c];
      for (let j = c; j <= k; j++) M[i][j] -= f * M[c][j];
    }
  }
  const x = new Array(k).fill(0);
  for (let i = k - 1; i >= 0; i--) {
    let v = M[i][k];
    for (let j = i + 1; j < k; j++) v -= M[i][j] * x[j];
    x[i] = v / M[i][i];
  }
  return x;
}

/** Jᵀ (J Jᵀ + λ² I)⁻¹ e, the damped least-squares step (book eq. 3.59), for a J_P that has lost rank. */
function dampedStep(J, e, lambda2) {
  const JJ = J.map((r, i) => J.map((s, j) => r.reduce((a, x, k) => a + x * s[k], 0) + (i === j ? lambda2 : 0)));
  const y = solveLinear(JJ, e);
  return y && J[0].map((_, k) => J.reduce((a, r, i) => a + r[k] * y[i], 0));
}

/** Newton–Raphson from q to the position p (m = n rows of J): q ← q + J_P⁻¹(q) (p − p_e(q)), as in chapter 03,
 *  Sec. 11, each step at most 0.5 rad (or m) per joint; where J_P is singular a damped least-squares step, and
 *  where even that does not move (on the z0 axis, whose ϑ1 column is zero) a nudge of 1e-3 off the singularity.
 *  The q with ‖p − p_e‖ ≤ tol, or null after 40 steps (out of reach, or still far). */
export function newton(kinematics, q, p, tol) {
  for (let step = 0; step <= 40; step++) {
    const kin = kinematics(q), pe = origin(kin.T[kin.T.length - 1]), J = kin.J.slice(0, p.length);
    const e = p.map((v, i) => v - pe[i]);
    if (Math.hypot(...e) <= tol) return q;
    if (step === 40) return null;
    let dq = solveLinear(J, e) || dampedStep(J, e, 1e-6 * Math.max(...J.flat().map(Math.abs)) ** 2);
    if (!dq) return null;
    const big = Math.max(...dq.map(Math.abs));
    if (big > 0.5) dq = dq.map((v) => (0.5 * v) / big);
    else if (big < 1e-12) dq = dq.map(() => 1e-3);
    q = q.map((v, i) => v + dq[i]);
  }
  return null;
}

// --- the camera: 2-D axes, or a 3-D orthographic view with elevation and azimuth as matplotlib's -------------

/** The camera of a scene in a box of the canvas ({left, top, width, height}, square for an arm view). */
function camera(scene, state, box) {
  const half = scene.half / state.zoom, [cx, cy, cz] = scene.center;
  if (scene.dim === 2) {
    const k = box.width / (2 * half);
    return { k, half, box, project: (p) => [box.left + (p[0] - cx + half) * k, box.top + (half - (p[1] - cy)) * k, 0] };
  }
  const el = (state.elev * Math.PI) / 180, az = (state.azim * Math.PI) / 180;
  const right = [-Math.sin(az), Math.cos(az), 0];
  const up = [-Math.sin(el) * Math.cos(az), -Math.sin(el) * Math.sin(az), Math.cos(el)];
  const toward = [Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az), Math.sin(el)];
  const dot = (u, p) => u[0] * (p[0] - cx) + u[1] * (p[1] - cy) + u[2] * (p[2] - cz);
  if (state.fit === undefined) {  // the cube's corners fill the box in the first view; turning keeps the scale
    const corners = [-1, 1].flatMap((i) => [-1, 1].flatMap((j) => [-1, 1].map((l) => [cx + i * half, cy + j * half, cz + l * half])));
    state.fit = Math.min(0.5 * box.width / Math.max(...corners.map((c) => Math.abs(dot(right, c)))),
                         0.5 * box.height / Math.max(...corners.map((c) => Math.abs(dot(up, c)))));
  }
  const k = state.fit * state.zoom, mid = [box.left + box.width / 2, box.top + box.height / 2];
  return { k, half, box, project: (p) => [mid[0] + k * dot(right, p), mid[1] - k * dot(up, p), dot(toward, p)] };
}

function niceStep(span) {  // 3 to 6 ticks over the span, as matplotlib's MaxNLocator
  const raw = span / 5, unit = Math.pow(10, Math.floor(Math.log10(raw)));
  return [1, 2, 2.5, 5, 10].map((m) => m * unit).find((s) => s >= raw);
}

function ticks(lo, hi) {
  const step = niceStep(hi - lo), out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) out.push(Math.abs(v) < 1e-12 ? 0 : v);
  return out;
}

const label = (v) => String(+v.toFixed(3)).replace("-", "\u2212");  // a true minus sign, as matplotlib's

// --- drawing ---------------------------------------------------------------------------------------------------

function polyline(ctx, cam, points, style) {
  ctx.save();
  ctx.strokeStyle = style.color; ctx.lineWidth = style.width || 1; ctx.globalAlpha = style.alpha ?? 1;
  ctx.lineCap = "round"; ctx.lineJoin = "round";
  if (style.dash) ctx.setLineDash(style.dash);
  ctx.beginPath();
  points.forEach((p, i) => { const [x, y] = cam.project(p); i ? ctx.lineTo(x, y) : ctx.moveTo(x, y); });
  ctx.stroke();
  ctx.restore();
}

function dots(ctx, cam, points, fill, edge, radius) {
  ctx.save();
  ctx.fillStyle = fill; ctx.strokeStyle = edge; ctx.lineWidth = 1.2;
  for (const p of points) {
    const [x, y] = cam.project(p);
    ctx.beginPath(); ctx.arc(x, y, radius, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
  }
  ctx.restore();
}

function text(ctx, cam, p, s, color, dx = 4, dy = -4, size = 11, align = "start", base = "alphabetic") {
  const [x, y] = cam.project(p);
  ctx.save(); ctx.fillStyle = color; ctx.font = `${size}px sans-serif`; ctx.textAlign = align; ctx.textBaseline = base; ctx.fillText(s, x + dx, y + dy); ctx.restore();
}

const add = (p, v, s = 1) => [p[0] + s * v[0], p[1] + s * v[1], p[2] + s * v[2]];
const column = (T, j) => [T[j], T[4 + j], T[8 + j]];
const origin = (T) => [T[3], T[7], T[11]];

/** The axes: a framed square with ticks in metres (2-D), or the floor grid and the cube's named edges (3-D). */
function drawAxes(ctx, cam, scene, named = true) {
  ctx.save();
  // without its ticks' labels and axis names when not ``named`` (the panels of a postures view share them)
  const write = named ? (s, x, y) => ctx.fillText(s, x, y) : () => {};
  const mark = named ? (...a) => text(ctx, cam, ...a) : () => {};
  ctx.strokeStyle = "#cccccc"; ctx.fillStyle = "#333333"; ctx.font = "10px sans-serif"; ctx.lineWidth = 1;
  const h = scene.dim === 3 ? scene.half : cam.half, [cx, cy, cz] = scene.center, unit = scene.unit ?? " [m]";
  if (scene.dim === 2) {
    const [x0, y0] = cam.project([cx - h, cy + h, 0]), [x1, y1] = cam.project([cx + h, cy - h, 0]);
    ctx.strokeStyle = "#333333"; ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
    ctx.textAlign = "center";  // each tick's label centred below its tick, or right-aligned left of it
    for (const v of ticks(cx - h, cx + h)) { const [x] = cam.project([v, cy - h, 0]); write(label(v), x, y1 + 14); ctx.beginPath(); ctx.moveTo(x, y1); ctx.lineTo(x, y1 - 4); ctx.stroke(); }
    write("x" + unit, (x0 + x1) / 2, y1 + 30);
    ctx.save(); ctx.translate(x0 - 42, (y0 + y1) / 2); ctx.rotate(-Math.PI / 2); write("y" + unit, 0, 0); ctx.restore();
    ctx.textAlign = "right";
    for (const v of ticks(cy - h, cy + h)) { const [, y] = cam.project([cx - h, v, 0]); write(label(v), x0 - 4, y + 3); ctx.beginPath(); ctx.moveTo(x0, y); ctx.lineTo(x0 + 4, y); ctx.stroke(); }
  } else {
    const z = cz - h, xs = ticks(cx - h, cx + h), ys = ticks(cy - h, cy + h);
    for (const v of xs) polyline(ctx, cam, [[v, cy - h, z], [v, cy + h, z]], { color: "#dddddd" });
    for (const v of ys) polyline(ctx, cam, [[cx - h, v, z], [cx + h, v, z]], { color: "#dddddd" });
    // as the view turns, x and y are named on the floor's front edges, and z on its leftmost corner (as matplotlib)
    const nearer = (a, b) => (cam.project(a)[2] >= cam.project(b)[2] ? 1 : -1);
    const ey = cy + h * nearer([cx, cy + h, z], [cx, cy - h, z]), ex = cx + h * nearer([cx + h, cy, z], [cx - h, cy, z]);
    const corners = [[cx - h, cy - h], [cx - h, cy + h], [cx + h, cy - h], [cx + h, cy + h]];
    const [zx, zy] = corners.reduce((a, b) => (cam.project([...b, z])[0] < cam.project([...a, z])[0] ? b : a));
    const [fx, fy] = cam.project([cx, cy, z]);
    const outward = (a, b) => {  // the unit normal of the edge a–b on the screen, away from the floor's middle
      const [ax, ay] = cam.project(a), [bx, by] = cam.project(b), n = Math.hypot(bx - ax, by - ay) || 1;
      const [nx, ny] = [-(by - ay) / n, (bx - ax) / n], side = nx * ((ax + bx) / 2 - fx) + ny * ((ay + by) / 2 - fy);
      return side < 0 ? [-nx, -ny] : [nx, ny];
    };
    const [ux, uy] = outward([cx - h, ey, z], [cx + h, ey, z]), [vx, vy] = outward([ex, cy - h, z], [ex, cy + h, z]);
    for (const v of xs) mark([v, ey, z], label(v), "#555555", 12 * ux, 12 * uy, 9, "center", "middle");
    for (const v of ys) mark([ex, v, z], label(v), "#555555", 12 * vx, 12 * vy, 9, "center", "middle");
    for (const v of ticks(cz - h, cz + h)) mark([zx, zy, v], label(v), "#555555", -8, 0, 9, "right", "middle");
    polyline(ctx, cam, [[zx, zy, z], [zx, zy, cz + h]], { color: "#bbbbbb" });
    // each axis name just past its ticks' labels, along the edge's normal: the half-extents of both boxes along it
    const extent = (s, size, nx, ny) => { ctx.font = `${size}px sans-serif`; return 0.5 * (ctx.measureText(s).width * Math.abs(nx) + size * Math.abs(ny)); };
    const away = (vs, name, nx, ny) => 12 + Math.max(0, ...vs.map((v) => extent(label(v), 9, nx, ny))) + extent(name, 11, nx, ny) + 3;
    const [dx, dy] = [away(xs, "x" + unit, ux, uy), away(ys, "y" + unit, vx, vy)];
    mark([cx, ey, z], "x" + unit, "#333333", dx * ux, dx * uy, 11, "center", "middle");
    mark([ex, cy, z], "y" + unit, "#333333", dy * vx, dy * vy, 11, "center", "middle");
    mark([zx, zy, cz + h], "z" + unit, "#333333", 0, -10, 11, "center");
  }
  ctx.restore();
}

/** Frames as arrows (x red, y green, z blue; no z in 2-D), each label beside its origin (frameLabels). */
function drawFrames(ctx, cam, scene, frames, scale, labels, alpha, width) {
  const shown = scene.dim === 2 ? [0, 1] : [0, 1, 2];
  frames.forEach((T) => {
    const o = origin(T), [ox, oy] = cam.project(o);
    for (const j of shown) {
      const tip = add(o, column(T, j), scale), [tx, ty] = cam.project(tip);
      polyline(ctx, cam, [o, tip], { color: COLORS["xyz"[j]], width, alpha });
      const len = Math.hypot(tx - ox, ty - oy);
      if (len < 4) continue;  // an axis seen end on
      const ux = (tx - ox) / len, uy = (ty - oy) / len, h = Math.min(7, 0.3 * len);
      ctx.save(); ctx.strokeStyle = COLORS["xyz"[j]]; ctx.lineWidth = width; ctx.globalAlpha = alpha; ctx.beginPath();
      ctx.moveTo(tx - h * (ux * 0.9 - uy * 0.45), ty - h * (uy * 0.9 + ux * 0.45)); ctx.lineTo(tx, ty);
      ctx.lineTo(tx - h * (ux * 0.9 + uy * 0.45), ty - h * (uy * 0.9 - ux * 0.45)); ctx.stroke(); ctx.restore();
    }
  });
  frameLabels(ctx, cam, frames, labels, shown, alpha);
}

/** Each frame's label on the screen, 6 px clear of its origin, in the direction away from its axes (as seen);
 *  a label that would cover one already placed turns about its origin, 45° at a time, to the first free place. */
function frameLabels(ctx, cam, frames, labels, shown, alpha) {
  const placed = [], H = 14;
  ctx.save(); ctx.font = "10px sans-serif"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
  frames.forEach((T, i) => {
    if (!labels[i]) return;
    const o = origin(T), [ox, oy] = cam.project(o), w = ctx.measureText(labels[i]).width + 4;
    const [ax, ay] = cam.project(add(o, [0, 1, 2].map((k) => -shown.reduce((acc, j) => acc + column(T, j)[k], 0))));
    const start = Math.hypot(ax - ox, ay - oy) > 1 ? Math.atan2(ay - oy, ax - ox) : (3 * Math.PI) / 4;  // end on: lower left
    const at = (angle) => {  // the label's centre, its box 6 px from the origin along `angle`
      const c = Math.cos(angle), s = Math.sin(angle), r = 6 + Math.min(Math.abs(w / 2 / (c || 1e-9)), Math.abs(H / 2 / (s || 1e-9)));
      return [ox + r * c, oy + r * s];
    };
    const free = ([x, y]) => placed.every(([px, py, pw]) => Math.abs(x - px) >= (w + pw) / 2 || Math.abs(y - py) >= H);
    const turns = [0, 1, -1, 2, -2, 3, -3, 4].map((k) => at(start + (k * Math.PI) / 4));
    const [lx, ly] = turns.find(free) ?? turns[0];
    placed.push([lx, ly, w]);
    ctx.globalAlpha = 0.75 * alpha; ctx.fillStyle = "#ffffff"; ctx.fillRect(lx - w / 2, ly - H / 2, w, H);
    ctx.globalAlpha = alpha; ctx.fillStyle = "#222222"; ctx.fillText(labels[i], lx, ly);
  });
  ctx.restore();
}

/** The sampled workspace: end-effector positions as faint dots, the nearer ones darker (depth, in 3-D). */
function drawCloud(ctx, cam, points) {
  const projected = points.map((p) => cam.project(p)), depths = projected.map((p) => p[2]);
  const near = Math.max(...depths), far = Math.min(...depths), span = near - far || 1;
  ctx.save(); ctx.fillStyle = "#1f77b4";
  for (const [x, y, d] of projected) { ctx.globalAlpha = 0.12 + 0.3 * (d - far) / span; ctx.fillRect(x - 1, y - 1, 2, 2); }
  ctx.restore();
}

function drawArm(ctx, cam, scene, kin) {
  const arm = scene.arm, frames = kin.T.slice(0, arm.n + 1), e = kin.T[arm.n + 1];
  const body = [origin(frames[0])];  // as SerialArm.skeleton: the offset d_i along z_{i-1}, then o_i, then p_e
  for (let i = 0; i < arm.n; i++) {
    if (Math.abs(kin.d[i]) > 1e-12) body.push(add(origin(frames[i]), column(frames[i], 2), kin.d[i]));
    body.push(origin(frames[i + 1]));
  }
  body.push(origin(e));
  if (scene.dim === 3 && arm.joint_axes) {  // z_{i-1} through joint i, past both ends of its offset d_i
    for (let i = 0; i < arm.n; i++) {
      const o = origin(frames[i]), z = column(frames[i], 2), L = arm.axis_length;
      polyline(ctx, cam, [add(o, z, Math.min(kin.d[i], 0) - L), add(o, z, Math.max(kin.d[i], 0) + L)],
               { color: COLORS.axis, width: 0.9, dash: [6, 3, 1, 3] });
    }
  }
  if (scene.dim === 2) {
    const [x, y] = cam.project(origin(frames[0]));
    ctx.fillStyle = "#000000"; ctx.fillRect(x - 5, y - 5, 10, 10);
  }
  polyline(ctx, cam, body, { color: COLORS.link, width: 4 });
  if (arm.frames) drawFrames(ctx, cam, scene, arm.tool ? [...frames, e] : frames, arm.frame_scale, arm.labels, 0.85, 1.2);
  dots(ctx, cam, frames.map(origin), "#ffffff", COLORS.link, 3.5);  // joints and the tip last: nothing hides them
  dots(ctx, cam, [origin(e)], COLORS.tip, COLORS.tip, 4);
}

function ellipsePoints(center, U, lengths, dim) {
  const A = U.map((row) => row.map((u, j) => u * lengths[j]));  // A = U diag(lengths)
  const at = (c) => [0, 1, 2].map((i) => (i < dim ? center[i] + A[i].reduce((acc, a, j) => acc + a * c[j], 0) : center[i]));
  const rings = [];
  const s = (n) => Array.from({ length: n }, (_, i) => (2 * Math.PI * i) / (n - 1));
  if (dim === 2) rings.push(s(121).map((t) => at([Math.cos(t), Math.sin(t)])));
  else {
    for (let m = 0; m < 6; m++) { const lon = (Math.PI * m) / 6; rings.push(s(49).map((t) => at([Math.cos(lon) * Math.sin(t), Math.sin(lon) * Math.sin(t), Math.cos(t)]))); }
    for (let m = 1; m < 6; m++) { const lat = (Math.PI * m) / 6; rings.push(s(49).map((t) => at([Math.sin(lat) * Math.cos(t), Math.sin(lat) * Math.sin(t), Math.cos(lat)]))); }
  }
  const axes = [];
  for (let j = 0; j < dim; j++) axes.push([at(U.map((_, i) => (i === j ? -1 : 0))), at(U.map((_, i) => (i === j ? 1 : 0)))]);
  return { rings, axes };
}

function drawEllipses(ctx, cam, scene, kin) {
  const rows = scene.dim === 2 ? [0, 1] : [0, 1, 2], center = origin(kin.T[scene.arm.n + 1]), drawn = [];
  for (const e of scene.ellipses) {
    const { U, lengths } = ellipseAxes(rows.map((r) => kin.J[r]), e.scale, e.force, e.cap);
    const { rings, axes } = ellipsePoints(center, U, lengths, scene.dim);
    for (const ring of rings) polyline(ctx, cam, ring, { color: e.color, width: scene.dim === 3 ? 0.6 : 1.5, alpha: scene.dim === 3 ? 0.36 : 0.8 });
    for (const a of axes) polyline(ctx, cam, a, { color: e.color, width: 0.8, alpha: 0.8 });
    for (const ring of rings) drawn.push(...ring.map(cam.project));
  }
  return drawn;  // the ellipses' points on the canvas, for the legend's place
}

/** The ellipses' legend inside the axes, one row each (legendLayout, legend), where it covers the fewest of the
 *  ellipses' points (bestPlace, as matplotlib's loc="best"). */
function ellipseLegend(ctx, scene, drawn) {
  if (scene.ellipses.length < 2) return;
  const layout = legendLayout(ctx, scene.ellipses.map((e) => [e.name, e.color]), 0);  // width 0: a row each
  const [left, top] = bestPlace(drawn, BOX, layout.width + 6, layout.height + 2);
  legend(ctx, layout, left + 3, top + 1);
}

function drawRotation(ctx, cam, scene, kin) {
  const R = kin.R, T = [R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0];
  drawFrames(ctx, cam, scene, [[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]], 1, [], 0.25, 2);
  drawFrames(ctx, cam, scene, [T], 1, ["R"], 1, 2);  // labelled R, as plot.rotation labels it
  const [ox, oy] = cam.project([0, 0, 0]);
  ["x'", "y'", "z'"].forEach((name, j) => {  // each name 10 px past its arrow's tip, along the arrow as seen
    const [tx, ty] = cam.project(column(T, j)), len = Math.hypot(tx - ox, ty - oy) || 1;
    ctx.save(); ctx.fillStyle = "#222222"; ctx.font = "12px sans-serif"; ctx.textAlign = "center"; ctx.textBaseline = "middle";
    ctx.fillText(name, tx + (10 * (tx - ox)) / len, ty + (10 * (ty - oy)) / len); ctx.restore();
  });
}

// --- a figure of line plots (the CLIK report), sent by the kernel at every run (robmod.plot.figure_scene) -------

function floats(view) {  // a line's points: float32 bytes, a binary buffer of the message
  return new Float32Array(view.buffer.slice(view.byteOffset, view.byteOffset + view.byteLength));
}

function logTicks(lo, hi) {
  const out = [];
  for (let e = Math.ceil(Math.log10(lo) - 1e-9); e <= Math.floor(Math.log10(hi) + 1e-9); e++) out.push(Math.pow(10, e));
  const step = Math.max(1, Math.ceil(out.length / 5));
  return out.filter((_, i) => i % step === 0);
}

const expLabel = (v) => { const e = Math.round(Math.log10(v)); return e === 0 ? "1" : `1e${e}`.replace("-", "\u2212"); };

function plotPanel(ctx, panel, box) {
  const { xlim, ylim, log } = panel, [x0, x1] = xlim;
  const fy = log ? Math.log10 : (v) => v, [y0, y1] = ylim.map(fy);
  const X = (x) => box.left + ((x - x0) / (x1 - x0)) * box.width;
  const Y = (y) => box.top + ((y1 - fy(y)) / (y1 - y0)) * box.height;
  ctx.save();
  ctx.font = "10px sans-serif"; ctx.fillStyle = "#333333"; ctx.strokeStyle = "#e6e6e6"; ctx.lineWidth = 1;
  for (const v of ticks(x0, x1)) {
    ctx.beginPath(); ctx.moveTo(X(v), box.top); ctx.lineTo(X(v), box.top + box.height); ctx.stroke();
    ctx.textAlign = "center"; ctx.fillText(label(v), X(v), box.top + box.height + 12);
  }
  for (const v of log ? logTicks(ylim[0], ylim[1]) : ticks(ylim[0], ylim[1])) {
    ctx.beginPath(); ctx.moveTo(box.left, Y(v)); ctx.lineTo(box.left + box.width, Y(v)); ctx.stroke();
    ctx.textAlign = "right"; ctx.fillText(log ? expLabel(v) : label(v), box.left - 3, Y(v) + 3);
  }
  ctx.textAlign = "center"; ctx.fillText(panel.xlabel, box.left + box.width / 2, box.top + box.height + 26);
  ctx.save(); ctx.translate(box.left - 38, box.top + box.height / 2); ctx.rotate(-Math.PI / 2); ctx.fillText(panel.ylabel, 0, 0); ctx.restore();
  ctx.font = "11px sans-serif"; ctx.fillText(panel.title, box.left + box.width / 2, box.top - 6);
  ctx.beginPath(); ctx.rect(box.left, box.top, box.width, box.height); ctx.clip();
  for (const c of panel.circles) {
    ctx.globalAlpha = c[4]; ctx.fillStyle = c[3]; ctx.beginPath();
    ctx.ellipse(X(c[0]), Y(c[1]), (c[2] * box.width) / (x1 - x0), (c[2] * box.height) / (y1 - y0), 0, 0, 2 * Math.PI); ctx.fill();
  }
  const drawn = [];  // the lines' points on the canvas, for the legend's place
  for (const line of panel.lines) {
    const pts = floats(line.points), d = line.dim;
    ctx.globalAlpha = line.alpha; ctx.strokeStyle = line.color; ctx.lineWidth = line.width; ctx.setLineDash(line.dash || []);
    if (line.width > 0) {
      ctx.beginPath();
      let pen = false;
      for (let i = 0; i < pts.length; i += d) {
        const x = pts[i], y = pts[i + 1];
        if (!Number.isFinite(x) || !Number.isFinite(y) || (log && y <= 0)) { pen = false; continue; }
        if (pen) { ctx.lineTo(X(x), Y(y)); along(drawn, drawn[drawn.length - 1], [X(x), Y(y)]); } else { ctx.moveTo(X(x), Y(y)); drawn.push([X(x), Y(y)]); }
        pen = true;
      }
      ctx.stroke();
    }
  }
  ctx.restore();
  ctx.save(); ctx.strokeStyle = "#333333"; ctx.strokeRect(box.left, box.top, box.width, box.height); ctx.restore();
  return drawn;
}

function stickPanel(ctx, panel, box) {
  const lims = [panel.xlim, panel.ylim, panel.dim === 3 ? panel.zlim : [0, 0]];
  const center = lims.map(([a, b]) => (a + b) / 2), half = Math.max(...lims.map(([a, b]) => (b - a) / 2));
  const scene = { dim: panel.dim, center, half }, state = { elev: panel.view?.[0] ?? 0, azim: panel.view?.[1] ?? 0, zoom: 1 };
  const side = Math.min(box.width, box.height), square = { left: box.left + (box.width - side) / 2, top: box.top + (box.height - side) / 2, width: side, height: side };
  const cam = camera(scene, state, square);
  if (panel.axis) drawAxes(ctx, cam, scene);
  for (const c of panel.circles) {
    const [x, y] = cam.project([c[0], c[1], 0]);
    ctx.save(); ctx.globalAlpha = c[4]; ctx.fillStyle = c[3]; ctx.beginPath(); ctx.arc(x, y, c[2] * cam.k, 0, 2 * Math.PI); ctx.fill(); ctx.restore();
  }
  for (const line of panel.lines) {
    const pts = floats(line.points), d = line.dim, points = [];
    for (let i = 0; i < pts.length; i += d) points.push([pts[i], pts[i + 1], d === 3 ? pts[i + 2] : 0]);
    let piece = [];
    const flush = () => { if (piece.length > 1 && line.width > 0) polyline(ctx, cam, piece, line); piece = []; };
    for (const q of points) (q.every(Number.isFinite) ? piece.push(q) : flush());
    flush();
    if (line.marker) dots(ctx, cam, points.filter((q) => q.every(Number.isFinite)), line.fill || line.color, line.color, Math.max(1.5, line.size / 2));
  }
  return square;
}

const ROW = 13;  // px between a legend's rows

/** A legend's entries in rows no wider than maxWidth: [{x, row, name, color}], and its width and height. */
function legendLayout(ctx, entries, maxWidth) {
  ctx.save(); ctx.font = "10px sans-serif";
  const items = [];
  let x = 0, row = 0, width = 0;
  for (const [name, color, dash, patch] of entries) {
    const w = 24 + ctx.measureText(name).width;
    if (x > 0 && x + w > maxWidth) { x = 0; row += 1; }
    items.push({ x, row, name, color, dash, patch }); x += w; width = Math.max(width, x);
  }
  ctx.restore();
  return { items, width: width - 4, height: (row + 1) * ROW };
}

/** A legend laid out by legendLayout, its top left corner at (left, top), on a white ground. */
function legend(ctx, layout, left, top) {
  if (!layout.items.length) return;
  ctx.save(); ctx.font = "10px sans-serif"; ctx.textAlign = "start";
  ctx.globalAlpha = 0.8; ctx.fillStyle = "#ffffff"; ctx.fillRect(left - 3, top - 1, layout.width + 6, layout.height + 2); ctx.globalAlpha = 1;
  for (const { x, row, name, color, dash, patch } of layout.items) {  // a line in its dashes, or a patch's colour
    const y = top + row * ROW + 10;
    if (patch) { ctx.fillStyle = color; ctx.fillRect(left + x + 2, y - 8, 10, 9); }
    else {
      ctx.strokeStyle = color; ctx.lineWidth = 2; ctx.setLineDash(dash || []);
      ctx.beginPath(); ctx.moveTo(left + x, y - 3); ctx.lineTo(left + x + 14, y - 3); ctx.stroke(); ctx.setLineDash([]);
    }
    ctx.fillStyle = "#222222"; ctx.fillText(name, left + x + 17, y);
  }
  ctx.restore();
}

/** The points every 5 px from a (already in `out`) to b, b included: a long straight line counts as much as a curve. */
function along(out, a, b) {
  const n = Math.min(100, Math.max(1, Math.ceil(Math.hypot(b[0] - a[0], b[1] - a[1]) / 5)));
  for (let i = 1; i <= n; i++) out.push([a[0] + ((b[0] - a[0]) * i) / n, a[1] + ((b[1] - a[1]) * i) / n]);
}

/** Where a legend of size (w, h) covers the fewest of the panel's drawn points, as matplotlib's loc="best":
 *  the corners first (upper right, upper left, lower left, lower right), then the middles of the sides. */
function bestPlace(points, box, w, h) {
  const pad = 4, L = box.left + pad, R = box.left + box.width - pad - w, T = box.top + pad, B = box.top + box.height - pad - h;
  const M = box.top + (box.height - h) / 2, C = box.left + (box.width - w) / 2;
  const places = [[R, T], [L, T], [L, B], [R, B], [R, M], [L, M], [C, B], [C, T]];
  const covered = ([x, y]) => points.reduce((n, [px, py]) => n + (px >= x - 3 && px <= x + w + 3 && py >= y - 3 && py <= y + h + 3), 0);
  return places.reduce((best, p) => (covered(p) < covered(best) ? p : best));
}

function drawFigure(ctx, figure) {
  const W = figure.width, H = figure.height;
  ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, W, H);
  ctx.fillStyle = "#222222"; ctx.font = "12px sans-serif"; ctx.textAlign = "center"; ctx.fillText(figure.title, W / 2, 16);
  for (const panel of figure.panels) {
    if (!panel.axis && panel.dim === 2) {  // a panel of text only
      for (const [t, fx, fy] of panel.texts) ctx.fillText(t, (panel.box[0] + fx * panel.box[2]) * W, (1 - panel.box[1] - fy * panel.box[3]) * H);
      continue;
    }
    const box = { left: panel.box[0] * W, top: (1 - panel.box[1] - panel.box[3]) * H, width: panel.box[2] * W, height: panel.box[3] * H };
    if (panel.equal) {  // the stick diagram's legend above it, in rows as wide as the panel (matplotlib: 2 columns)
      const square = stickPanel(ctx, panel, box), layout = legendLayout(ctx, panel.legend, square.width);
      legend(ctx, layout, square.left, square.top - 4 - layout.height);
    } else {
      const drawn = plotPanel(ctx, panel, box), layout = legendLayout(ctx, panel.legend, box.width - 8);
      legend(ctx, layout, ...bestPlace(drawn, box, layout.width, layout.height));
    }
  }
}

// --- the view ----------------------------------------------------------------------------------------------------

/** The panels of a postures view: the same camera in each (turning one turns all), the arm at its posture with
 *  the z axes of the frames ``z_axes`` as arrows, the target as a black cross, the posture's label above it; faded
 *  while Newton has not reached the target. */
function drawPostures(ctx, scene, state, tracked, p) {
  const { cols, rows, panel, z_axes: zAxes, arrow } = scene.postures;
  const target = scene.dim === 2 ? [p[0], p[1], 0] : p;
  tracked.forEach((t, k) => {
    const left = (k % cols) * panel, top = 26 + Math.floor(k / cols) * panel;
    const box = scene.dim === 2 ? { left: left + 50, top: top + 22, width: panel - 62, height: panel - 62 }  // room for ticks
      : { left: left + 14, top: top + 18, width: panel - 28, height: panel - 58 };
    const cam = camera(scene, state, box);
    ctx.save();
    ctx.beginPath(); ctx.rect(left, top, panel, panel); ctx.clip();
    drawAxes(ctx, cam, scene, k === (rows - 1) * cols);  // ticks and names on the bottom-left panel only
    drawArm(ctx, cam, scene, t.kin);
    for (const i of zAxes) {  // z_i, the axis of joint i + 1: a flipped axis tells two postures on one segment apart
      const o = origin(t.kin.T[i]), z = add(o, column(t.kin.T[i], 2), arrow);
      polyline(ctx, cam, [o, z], { color: COLORS.z, width: 2 });
      dots(ctx, cam, [z], COLORS.z, COLORS.z, 2.5);
    }
    if (!t.reached) { ctx.fillStyle = "rgba(255, 255, 255, 0.65)"; ctx.fillRect(left, top, panel, panel); }
    // over the fade, the target stays plain; one off the panel is drawn grey at its edge
    const [tx, ty] = cam.project(target), x = Math.min(Math.max(tx, left + 8), left + panel - 8);
    const y = Math.min(Math.max(ty, top + 22), top + panel - 8);
    ctx.strokeStyle = x === tx && y === ty ? "#000000" : "#999999"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x - 5, y - 5); ctx.lineTo(x + 5, y + 5); ctx.moveTo(x - 5, y + 5); ctx.lineTo(x + 5, y - 5); ctx.stroke();
    ctx.fillStyle = t.reached ? "#222222" : "#b00000"; ctx.font = "11px sans-serif"; ctx.textAlign = "center";
    ctx.fillText(`(${String.fromCharCode(97 + k)}) ${t.label}${t.reached ? "" : " (not reached)"}`, left + panel / 2, top + 13);
    ctx.restore();
  });
  ctx.textAlign = "start";
}

async function controlModels(model) {
  const ids = model.get("controls").map((ref) => ref.replace(/^IPY_MODEL_/, ""));
  return Promise.all(ids.map((id) => model.widget_manager.get_model(id)));
}

function render({ model, el }) {
  const scene = model.get("scene"), ratio = window.devicePixelRatio || 1;
  const [W, H] = scene.figure ? [scene.width, scene.height]
    : scene.postures ? [scene.postures.cols * scene.postures.panel, 26 + scene.postures.rows * scene.postures.panel]
      : [SIZE, SIZE];
  const canvas = document.createElement("canvas");
  canvas.width = Math.round(W * ratio); canvas.height = Math.round(H * ratio);
  canvas.style.width = `${W}px`; canvas.style.height = `${H}px`;
  canvas.style.cursor = scene.dim === 3 ? "grab" : "default";
  el.appendChild(canvas);
  const kinematics = scene.kinematics ? new Function("values", scene.kinematics) : null;  // eslint-disable-line no-new-func
  const state = { elev: scene.view?.[0] ?? 0, azim: scene.view?.[1] ?? 0, zoom: 1 }, first = { ...state };
  if (!scene.figure && !scene.postures) camera(scene, state, BOX);  // fixes state.fit
  let controls = [], pending = false, frames = 0, tracked = [];
  const target = () => controls.map((m) => m.get("value"));

  function follow() {  // every posture to the sliders' target, by Newton from where it is
    const p = target();
    tracked = tracked.map((t) => {
      const q = newton(kinematics, t.q, p, scene.postures.tol);
      return q ? { ...t, q, kin: kinematics(q), reached: true } : { ...t, reached: false };
    });
  }

  function answered() {  // the kernel's closed-form postures (for the target it was sent), then on to the sliders'
    const { q, labels } = model.get("postures");
    if (q && q.length) {
      tracked = q.map((qk, k) => ({ q: qk, label: labels[k], kin: kinematics(qk), reached: true }));
      follow();
    } else {
      tracked = tracked.map((t) => ({ ...t, reached: false }));  // none (out of reach): the last ones stay, faded
    }
    redraw();
  }

  function draw() {  // the page shows the canvas only after this task: no half-drawn frame, no buffer needed
    pending = false;
    const ctx = canvas.getContext("2d");
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, W, H);
    if (scene.figure) {
      const figure = model.get("figure");
      if (figure.panels) drawFigure(ctx, figure);
    } else if (scene.postures) {
      const p = target();
      ctx.fillStyle = "#222222"; ctx.font = "12px sans-serif"; ctx.textAlign = "center";
      ctx.fillText(`${scene.title} p = [${p.map(label).join(", ")}] m`, W / 2, 16);
      drawPostures(ctx, scene, state, tracked, p);
    } else {
      const cam = camera(scene, state, BOX), kin = kinematics(controls.map((m) => m.get("value")));
      drawAxes(ctx, cam, scene);
      ctx.save();
      if (scene.dim === 2) { ctx.beginPath(); ctx.rect(BOX.left, BOX.top, BOX.width, BOX.height); ctx.clip(); }  // as matplotlib clips to the axes
      if (scene.cloud?.length) drawCloud(ctx, cam, scene.cloud);
      if (scene.arm) drawArm(ctx, cam, scene, kin);
      const drawn = scene.ellipses ? drawEllipses(ctx, cam, scene, kin) : [];
      if (scene.rotation) drawRotation(ctx, cam, scene, kin);
      ctx.restore();
      if (scene.ellipses) ellipseLegend(ctx, scene, drawn);
      ctx.fillStyle = "#222222"; ctx.font = "12px sans-serif"; ctx.textAlign = "center";
      ctx.fillText(scene.title, SIZE / 2, 18); ctx.textAlign = "start";
    }
    canvas.dataset.frames = String(++frames);  // a frame counter, for tests and benchmarks/browser_latency.py
  }
  const redraw = () => { if (!pending) { pending = true; requestAnimationFrame(draw); } };

  if (scene.dim === 3) {  // turn with the left button, zoom with the wheel, double click: the first view
    let drag = null;
    canvas.addEventListener("pointerdown", (ev) => { drag = [ev.clientX, ev.clientY]; canvas.setPointerCapture(ev.pointerId); canvas.style.cursor = "grabbing"; });
    canvas.addEventListener("pointermove", (ev) => {
      if (!drag) return;
      state.azim -= 0.5 * (ev.clientX - drag[0]);
      state.elev = Math.max(-90, Math.min(90, state.elev + 0.5 * (ev.clientY - drag[1])));
      drag = [ev.clientX, ev.clientY]; redraw();
    });
    canvas.addEventListener("pointerup", () => { drag = null; canvas.style.cursor = "grab"; });
    canvas.addEventListener("wheel", (ev) => { ev.preventDefault(); state.zoom = Math.max(0.25, Math.min(8, state.zoom * Math.exp(-0.001 * ev.deltaY))); redraw(); }, { passive: false });
    canvas.addEventListener("dblclick", () => { Object.assign(state, first); redraw(); });
  }
  const moved = scene.postures ? () => { follow(); redraw(); } : redraw;
  model.on("change:figure", redraw);
  if (scene.postures) model.on("change:postures", answered);
  controlModels(model).then((models) => {
    controls = models;
    if (!scene.figure) for (const m of models) m.on("change:value", moved);
    if (scene.postures) answered(); else draw();
  });
  return () => {
    model.off("change:figure", redraw); model.off("change:postures", answered);
    for (const m of controls) m.off("change:value", moved);
  };
}

export default { render };
