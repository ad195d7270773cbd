// The report's page: summary, 3D viewer with the sequences as flying parts, ranked sequences,
// liaison graph and blocking heatmap. Text from the data is only ever set with textContent.
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('archimedes-data').textContent);
  var report = (window.__report = { ready: false, data: data });
  var names = data.parts.map(function (p) { return p.name; });
  var N = names.length;

  function el(tag, text, cls) {
    var e = document.createElement(tag);
    if (text !== undefined && text !== null) e.textContent = String(text);
    if (cls) e.className = cls;
    return e;
  }
  function bytesOf(b64) {
    var bin = atob(b64);
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return bytes;
  }
  function fmtVec(v) {
    return '(' + v.map(function (x) { return Math.abs(x) < 5e-5 ? '0' : (+x.toPrecision(4)).toString(); }).join(', ') + ')';
  }
  function countText(c) {
    var t = c.decimal.length <= 24 ? c.decimal : '~10^' + c.log10.toFixed(2);
    return c.exact ? t : '\u2265 ' + t + ' (lower bound: the ' + c.stopped_by + ' budget ran out)';
  }
  // Stuck groups of a proof: red first, then colours far from it and from each other.
  var groupColors = [0xd62828, 0x1d4ed8, 0x2a9d3f, 0xe09f00, 0x7b2cbf, 0x00a6a6, 0xd9480f, 0x5c677d];
  function groupColor(i) {
    if (i < groupColors.length) return new THREE.Color(groupColors[i]);
    return new THREE.Color().setHSL((i * 0.618034) % 1, 0.75, 0.45);
  }

  // Parts: a qualitative palette (Tableau 10), then its hues turned a little each round, lighter
  // and darker in turn (the turn keeps them apart where the lightness reaches its bounds).
  var partPalette = [0x4e79a7, 0xf28e2b, 0xe15759, 0x76b7b2, 0x59a14f, 0xedc948, 0xb07aa1, 0xff9da7, 0x9c755f, 0xbab0ac];
  function color(i) {
    var c = new THREE.Color(partPalette[i % partPalette.length]);
    var round = Math.floor(i / partPalette.length);
    if (round === 0) return c;
    var hsl = {};
    c.getHSL(hsl);
    var shift = 0.12 * Math.ceil(round / 2) * (round % 2 ? 1 : -1);
    return c.setHSL((hsl.h + 0.035 * round) % 1, hsl.s, Math.min(0.82, Math.max(0.22, hsl.l + shift)));
  }

  // ---- summary -------------------------------------------------------------------------
  document.getElementById('input-line').textContent = data.input + ' (' + data.format + ', ' + data.units + ')';
  var verdict = document.getElementById('verdict');
  if (data.feasible) {
    verdict.appendChild(el('span', 'Feasible: a plan exists.', 'verdict-ok'));
  } else {
    verdict.appendChild(el('span', 'Not feasible: no assembly plan exists.', 'verdict-no'));
    if (data.proof.length) verdict.appendChild(el('p', data.proof[0]));
  }
  var rows = [
    ['Input', data.input],
    ['Parts', N + ' (' + data.triangles + ' triangles)'],
    ['Units', data.units],
    ['Contacts', data.contacts.length + ' patches between ' + data.liaisons.length + ' liaison pairs'],
    ['Directions', data.directions.length],
    ['Linear sequences', countText(data.counts.linear)],
    ['Assembly trees', countText(data.counts.trees)],
    ['Mode', data.workcell ? (data.orientations > 2 ? 'workcell (downward insertions, inversions and turns on a positioner)' : 'workcell (downward insertions, inversions)') : 'free (any direction)']
  ];
  // Under the stability rule: beside the other counts, before the mode.
  if (data.counts.standing) rows.splice(rows.length - 1, 0, ['Linear sequences that stand', countText(data.counts.standing)]);
  if (data.counts.standing_trees) rows.splice(rows.length - 1, 0, ['Assembly trees that stand', countText(data.counts.standing_trees)]);
  if (data.ranked.length) {
    var best = data.ranked[0];
    var terms = Object.keys(best.terms).map(function (k) { return k.replace(/_/g, ' ') + ' ' + best.terms[k]; });
    rows.push(['Best cost', best.cost + ' (' + terms.join(', ') + ')' + (best.optimal ? ', optimal' : '')]);
  }
  var sc = data.score;
  rows.push(['Assemblability score', sc.score.toFixed(1) + ' of 100 (cost ' + sc.cost.toFixed(2) + ', directions ' +
             sc.directions.toFixed(2) + ', freedom ' + sc.freedom.toFixed(2) + ', free parts ' + sc.free_parts.toFixed(2) + ')']);
  rows.push(['Stage timings', data.timings.map(function (t) { return t.name + ' ' + t.seconds.toFixed(2) + ' s'; }).join(', ')]);
  rows.push(['Contact tolerance', data.contact_tolerance.toPrecision(4) + ' ' + data.units]);
  rows.push(['Tool version', data.tool_version]);
  var summaryTable = document.getElementById('summary-table');
  rows.forEach(function (r) {
    var tr = el('tr');
    tr.appendChild(el('th', r[0]));
    var td = el('td', r[1]);
    if (/lower bound/.test(String(r[1]))) td.className = 'lower-bound';
    tr.appendChild(td);
    summaryTable.appendChild(tr);
  });
  var notes = document.getElementById('notes');
  data.notes.forEach(function (n) { notes.appendChild(el('p', n)); });
  document.getElementById('warnings-title').textContent = 'Validation warnings (' + data.warnings.length + ')';
  var warnings = document.getElementById('warnings');
  data.warnings.forEach(function (w) { warnings.appendChild(el('li', w.code + ': ' + w.message)); });
  document.getElementById('inferred-title').textContent =
      'Declarations inferred from the geometry (' + data.inferred.length + ', in inferred.anf)';
  var inferred = document.getElementById('inferred');
  data.inferred.forEach(function (f) {
    var li = el('li');
    li.appendChild(el('code', f.line));
    li.appendChild(document.createTextNode(' \u2014 ' + f.evidence));
    inferred.appendChild(li);
  });

  // ---- 3D viewer -----------------------------------------------------------------------
  var canvas = document.getElementById('canvas');
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xeef1f4);
  var scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  var sun = new THREE.DirectionalLight(0xffffff, 0.7);
  sun.position.set(1, 1.5, 2);
  scene.add(sun);
  var fill = new THREE.DirectionalLight(0xffffff, 0.3);
  fill.position.set(-1.5, -1, -0.5);
  scene.add(fill);
  var product = new THREE.Group();
  scene.add(product);

  // A mesh with normals per triangle corner: the area-weighted normals of the triangles at
  // the corner's vertex that turn less than the crease angle from the corner's own, so flat
  // faces meeting at an edge stay flat (no streaks) and curved ones stay smooth.
  var creaseCosine = Math.cos(30 * Math.PI / 180);
  function creasedGeometry(positions, indices) {
    var triangles = indices.length / 3, vertexCount = positions.length / 3;
    var faceNormals = new Float32Array(triangles * 3), unit = new Float32Array(triangles * 3);
    var start = new Uint32Array(vertexCount + 1);
    for (var i = 0; i < indices.length; i++) start[indices[i] + 1]++;
    for (var v = 0; v < vertexCount; v++) start[v + 1] += start[v];
    var fill = start.slice(0, vertexCount), incident = new Uint32Array(indices.length);
    for (var t = 0; t < triangles; t++) {
      var a = 3 * indices[3 * t], b = 3 * indices[3 * t + 1], c = 3 * indices[3 * t + 2];
      var ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1], uz = positions[b + 2] - positions[a + 2];
      var vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1], vz = positions[c + 2] - positions[a + 2];
      var nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      var length = Math.sqrt(nx * nx + ny * ny + nz * nz) || 1;
      faceNormals[3 * t] = nx; faceNormals[3 * t + 1] = ny; faceNormals[3 * t + 2] = nz;
      unit[3 * t] = nx / length; unit[3 * t + 1] = ny / length; unit[3 * t + 2] = nz / length;
      for (var k = 0; k < 3; k++) incident[fill[indices[3 * t + k]]++] = t;
    }
    var outPositions = new Float32Array(triangles * 9), outNormals = new Float32Array(triangles * 9);
    for (var t2 = 0; t2 < triangles; t2++) {
      for (var k2 = 0; k2 < 3; k2++) {
        var w = indices[3 * t2 + k2], o = 9 * t2 + 3 * k2;
        outPositions[o] = positions[3 * w]; outPositions[o + 1] = positions[3 * w + 1]; outPositions[o + 2] = positions[3 * w + 2];
        var sx = 0, sy = 0, sz = 0;
        for (var j = start[w]; j < start[w + 1]; j++) {
          var u = incident[j];
          if (unit[3 * u] * unit[3 * t2] + unit[3 * u + 1] * unit[3 * t2 + 1] + unit[3 * u + 2] * unit[3 * t2 + 2] < creaseCosine) continue;
          sx += faceNormals[3 * u]; sy += faceNormals[3 * u + 1]; sz += faceNormals[3 * u + 2];
        }
        var sl = Math.sqrt(sx * sx + sy * sy + sz * sz) || 1;
        outNormals[o] = sx / sl; outNormals[o + 1] = sy / sl; outNormals[o + 2] = sz / sl;
      }
    }
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(outPositions, 3));
    geometry.setAttribute('normal', new THREE.BufferAttribute(outNormals, 3));
    return geometry;
  }

  // Parts that are copies of one shape share its geometry, each placed at its offset.
  var shapeGeometries = data.shapes.map(function(shape) {
    var geometry = creasedGeometry(
        new Float32Array(bytesOf(shape.positions).buffer),
        new Uint32Array(bytesOf(shape.indices).buffer));
    geometry.computeBoundingBox();
    return geometry;
  });
  var box = new THREE.Box3();
  var partObjects = data.parts.map(function(p, i) {
    var geometry = shapeGeometries[p.shape];
    var offset = new THREE.Vector3(p.offset[0], p.offset[1], p.offset[2]);
    var bounds = geometry.boundingBox.clone().translate(offset);  // in the product's frame
    if (geometry.attributes.position.count) box.union(bounds);
    var material = new THREE.MeshPhongMaterial({ color: color(i), side: THREE.DoubleSide, transparent: true });
    var mesh = new THREE.Mesh(geometry, material);
    mesh.position.copy(offset);
    mesh.userData.part = i;
    var holder = new THREE.Group();
    holder.add(mesh);
    product.add(holder);
    return {holder: holder, mesh: mesh, material: material, bounds: bounds};
  });
  var center = box.isEmpty() ? new THREE.Vector3() : box.getCenter(new THREE.Vector3());
  var diagonal = box.isEmpty() ? 1 : box.getSize(new THREE.Vector3()).length() || 1;
  product.position.copy(center).multiplyScalar(-1);
  var pivot = new THREE.Group();  // inversions turn the product about x through its centre
  scene.remove(product);
  pivot.add(product);
  scene.add(pivot);
  var camera = new THREE.PerspectiveCamera(40, 1, diagonal / 1000, diagonal * 100);
  camera.up.set(0, 0, 1);
  camera.position.set(diagonal * 0.9, -diagonal * 1.2, diagonal * 0.8);
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.target.set(0, 0, 0);
  controls.update();
  controls.addEventListener('change', render);
  var flight = diagonal * 0.6;

  document.getElementById('display-note').textContent = data.display_simplified
      ? 'Display meshes simplified for the viewer: ' + data.display_triangles + ' of ' + data.triangles + ' triangles shown (the analysis used all of them).'
      : data.triangles + ' triangles.';

  // The proof's witness points (no plan): where each stuck group's parts meet what blocks
  // them, in the group's colour, drawn over the parts so that none hides inside one.
  // Each a dot ringed in white and black, so it shows on parts of its own colour too; drawn
  // in the parts' (transparent) pass, after them.
  var witnessGeometry = new THREE.SphereBufferGeometry(diagonal * 0.008, 12, 8);
  function overlay(color) {
    return new THREE.MeshBasicMaterial({ color: color, depthTest: false, depthWrite: false, transparent: true });
  }
  var ringMaterials = [overlay(0x111111), overlay(0xffffff)];
  var witnessMarkers = (data.witnesses || []).map(function (w) {
    var m = new THREE.Group();
    [[1.9, ringMaterials[0]], [1.45, ringMaterials[1]],
     [1, overlay(groupColor(w.group))]].forEach(function (layer, k) {
      var sphere = new THREE.Mesh(witnessGeometry, layer[1]);
      sphere.scale.setScalar(layer[0]);
      sphere.renderOrder = 10 + k;
      m.add(sphere);
    });
    m.position.set(w.point[0], w.point[1], w.point[2]);
    m.userData.witness = w;
    product.add(m);
    return m;
  });

  // Weld markers, one per weld step of the selected sequence.
  var markerGeometry = new THREE.SphereBufferGeometry(diagonal * 0.012, 12, 8);
  var markerMaterial = new THREE.MeshBasicMaterial({ color: 0xff3b1f });
  var markers = [];

  // The contact forces that hold each state of a plan checked to stand (DESIGN.md section
  // 12): arrows ending where they act, pushing the part they hold, longer as they are larger
  // (a quarter of the product's size for the largest).
  var supportGroup = new THREE.Group();
  product.add(supportGroup);
  var supportShown = null;
  function showSupport(state) {  // the state after step `state`, or -1 for none
    var support = sequence && sequence.support && state >= 0 ? sequence.support[state] : null;
    if (support === supportShown) return support;
    supportShown = support;
    while (supportGroup.children.length) supportGroup.remove(supportGroup.children[0]);
    if (!support) return support;
    var largest = support.forces.reduce(function(m, f) {
      return Math.max(m, Math.hypot(f[3], f[4], f[5]));
    }, 0);
    support.forces.forEach(function(f) {
      var v = new THREE.Vector3(f[3], f[4], f[5]);
      var length =
          largest > 0 && v.length() > 0 ? diagonal * (0.08 + 0.17 * v.length() / largest) : 0;
      if (!(length > 0)) return;
      v.normalize();
      var from = new THREE.Vector3(f[0], f[1], f[2]).sub(v.clone().multiplyScalar(length));
      var arrow = new THREE.ArrowHelper(v, from, length, 0x1f9d55, length * 0.3, length * 0.15);
      // Drawn over the parts: the forces act where parts meet, inside the product.
      [arrow.line, arrow.cone].forEach(function(o) {
        o.material.depthTest = false;
        o.renderOrder = 10;
      });
      supportGroup.add(arrow);
    });
    return support;
  }
  report.supportArrows = function() {
    return supportGroup.children.length;
  };

  // ---- the workcell view (seed 2.4.6): tray, fixture, inverter and gripper ----------------
  var mode = 'flying';
  var cellGroup = new THREE.Group();
  cellGroup.visible = false;
  scene.add(cellGroup);
  var size = box.isEmpty() ? new THREE.Vector3(1, 1, 1) : box.getSize(new THREE.Vector3());
  function slab(w, d, h, color) {
    return new THREE.Mesh(new THREE.BoxBufferGeometry(w, d, h), new THREE.MeshPhongMaterial({ color: color }));
  }
  var floorZ = -size.z / 2 - diagonal * 0.02;
  var fixture = slab(size.x * 1.3 + diagonal * 0.1, size.y * 1.3 + diagonal * 0.1, diagonal * 0.03, 0x8a939c);
  fixture.position.set(0, 0, floorZ - diagonal * 0.015);
  cellGroup.add(fixture);
  var trayOrigin = new THREE.Vector3(-diagonal * 0.9, -diagonal * 1.6, floorZ);
  // One slot per part, as wide as the widest part.
  var trayPitch = partObjects.reduce(function(w, o) {
    var bb = o.bounds;
    return bb.isEmpty() ? w :
                          Math.max(w, 1.15 * Math.max(bb.max.x - bb.min.x, bb.max.y - bb.min.y));
  }, diagonal * 0.05);
  // Slots in a square grid, row after row away from the fixture.
  var trayColumns = Math.max(1, Math.ceil(Math.sqrt(N))), trayRows = Math.max(1, Math.ceil(N / trayColumns));
  var tray = slab(trayPitch * trayColumns, trayPitch * trayRows, diagonal * 0.02, 0xc9b38a);
  tray.position.set(trayOrigin.x + trayPitch * (trayColumns - 1) / 2, trayOrigin.y - trayPitch * (trayRows - 1) / 2,
                    floorZ - diagonal * 0.01);
  cellGroup.add(tray);
  var inverterAt = new THREE.Vector3(diagonal * 1.6, 0, 0);
  var inverter = slab(diagonal * 0.15, diagonal * 0.5, diagonal * 0.5, 0x5b6770);
  inverter.position.set(inverterAt.x + diagonal * 0.45, 0, 0);
  cellGroup.add(inverter);
  var gripperColors = { vacuum: 0x2f6fdb, parallel_jaw: 0xe07b1f };
  var gripper = new THREE.Group();
  var gripperBody = slab(diagonal * 0.06, diagonal * 0.06, diagonal * 0.25, 0x999999);
  gripperBody.position.z = diagonal * 0.125;
  gripper.add(gripperBody);
  cellGroup.add(gripper);
  var xAxis = new THREE.Vector3(1, 0, 0), yAxis = new THREE.Vector3(0, 1, 0);
  // An orientation as the cell holds the product: [degrees about x, then about y].
  function turnQuaternion(t) {
    var qx = new THREE.Quaternion().setFromAxisAngle(xAxis, t[0] * Math.PI / 180);
    return new THREE.Quaternion().setFromAxisAngle(yAxis, t[1] * Math.PI / 180).multiply(qx);
  }
  // The product's orientation at time k + frac: an invert or turn step rotates it.
  function currentQuaternion(k, frac, steps) {
    if (!sequence || !steps || sequence.kind === 'motions') return new THREE.Quaternion();
    var s = sequence.steps[Math.min(k, steps - 1)];
    var to = turnQuaternion(s.orientation);
    if (k < steps && s.kind === 'invert') return turnQuaternion(s.from).slerp(to, frac);
    return to;
  }
  var partCentres = data.parts.map(function(p, i) {
    var bb = partObjects[i].bounds;
    return bb.isEmpty() ? new THREE.Vector3() : bb.getCenter(new THREE.Vector3());
  });
  function smooth(t) { return t * t * (3 - 2 * t); }

  var sequence = null;  // the selected ranked sequence
  var time = 0;
  var playing = false;
  var timeline = [];    // per part: the mate steps that move it, and its first step

  // The multi-move disassembly as a sequence to play: each step moves its parts by its
  // direction times its distance (a removal: until they clear the rest), from the assembled
  // product (time 0) to every part apart.
  var motionSequence = data.motions ? {
    kind: 'motions',
    text: data.motions.moves
              .map(function(m) {
                return m.text;
              })
              .join('\n'),
    steps: data.motions.moves.map(function(m) {
      return {
        kind: 'motion',
        text: m.text,
        moving: m.parts,
        by: new THREE.Vector3(m.direction[0], m.direction[1], m.direction[2])
                .multiplyScalar(m.distance)
      };
    })
  } :
                                      null;
  function motionOffset(p, k, frac) {  // part p's displacement at time k + frac
    var offset = new THREE.Vector3();
    motionSequence.steps.forEach(function(s, j) {
      if (j > k || s.moving.indexOf(p) < 0) return;
      offset.add(j < k ? s.by : s.by.clone().multiplyScalar(frac));
    });
    return offset;
  }
  function selectSequence(index) {
    markers.forEach(function (m) { product.remove(m); });
    markers = [];
    sequence = index === 'motions' ? motionSequence : data.ranked[index] || null;
    cellPlans = null;
    timeline = names.map(function () { return { first: Infinity, mates: [] }; });
    if (sequence && sequence.kind !== 'motions') {
      sequence.steps.forEach(function (s, k) {
        if (s.kind === 'mate') {
          var away = new THREE.Vector3(s.insertion[0], s.insertion[1], s.insertion[2]).multiplyScalar(-flight);
          s.moving.forEach(function (p) {
            timeline[p].mates.push({ step: k, away: away });
            timeline[p].first = Math.min(timeline[p].first, k);
          });
        } else if (s.kind === 'weld') {
          var m = new THREE.Mesh(markerGeometry, markerMaterial);
          m.position.set(s.point[0], s.point[1], s.point[2]);
          m.userData.step = k;
          product.add(m);
          markers.push(m);
        }
      });
    }
    var slider = document.getElementById('slider');
    slider.max = sequence ? sequence.steps.length : 0;
    document.getElementById('plan-text').textContent = sequence ? sequence.text : data.proof.map(function (l) { return '# ' + l; }).join('\n');
    Array.prototype.forEach.call(document.querySelectorAll('#ranked tbody tr'), function (tr, i) {
      tr.className = i === index ? 'selected' : '';
    });
    document.getElementById('sequence-select').value = String(index);
    // Open on the assembled product: the end of an assembly, the start of a disassembly.
    setTime(sequence && sequence.kind !== 'motions' ? sequence.steps.length : 0);
  }

  // Workcell view: parts wait in the tray in order of use, are carried up, over and down onto
  // the fixture; the product visits the inverter to be turned over.
  var useOrder = [];
  var cellPlans = null;
  function cellPlan() {
    if (cellPlans) return cellPlans;
    useOrder = [];
    sequence.steps.forEach(function (s) {
      if (s.kind === 'mate') s.moving.forEach(function (p) { if (useOrder.indexOf(p) < 0) useOrder.push(p); });
    });
    cellPlans = true;
    return cellPlans;
  }
  function traySlot(p) {
    var i = Math.max(0, useOrder.indexOf(p));
    return new THREE.Vector3(trayOrigin.x + trayPitch * (i % trayColumns), trayOrigin.y - trayPitch * Math.floor(i / trayColumns),
                             trayOrigin.z + diagonal * 0.05);
  }
  // World position of a part's centre in its final pose, given the product's current turn.
  function finalWorld(p, turn) {
    return partCentres[p].clone().add(product.position).applyQuaternion(turn);
  }
  // Where the product is carried: to the inverter and back during an invert or turn step.
  function pivotOffset(k, frac, steps) {
    var s = k < steps ? sequence.steps[k] : null;
    if (!s || s.kind !== 'invert') return new THREE.Vector3();
    var out = frac < 0.3 ? smooth(frac / 0.3) : frac < 0.7 ? 1 : 1 - smooth((frac - 0.7) / 0.3);
    return inverterAt.clone().multiplyScalar(out);
  }
  function positionCell(k, frac, steps) {
    cellPlan();
    var turn = currentQuaternion(k, frac, steps), unturn = turn.clone().conjugate();
    var carried = pivotOffset(k, frac, steps);
    partObjects.forEach(function (o, p) {
      var line = timeline[p];
      var world = null;
      if (k < line.first) {
        world = traySlot(p);
      } else if (k === line.first && frac < 1) {
        var from = traySlot(p), to = finalWorld(p, turn);
        var lift = Math.max(from.z, to.z) + diagonal * 0.6;
        if (frac < 0.3) world = new THREE.Vector3(from.x, from.y, from.z + (lift - from.z) * smooth(frac / 0.3));
        else if (frac < 0.7) {
          var t = smooth((frac - 0.3) / 0.4);
          world = new THREE.Vector3(from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t, lift);
        } else world = new THREE.Vector3(to.x, to.y, lift + (to.z - lift) * smooth((frac - 0.7) / 0.3));
      }
      o.holder.visible = true;
      if (world) {
        // Into the product's frame (the holder lives there): undo the turn and the centring.
        var local = world.clone().sub(carried).applyQuaternion(unturn).sub(product.position).sub(partCentres[p]);
        o.holder.position.copy(local);
      } else {
        o.holder.position.set(0, 0, 0);
      }
    });
  }
  var cellState = 'place', cellGripper = '';
  function placeCellObjects(k, frac, steps) {
    var s = k < steps ? sequence.steps[k] : null;
    // The seed's state machine: the verb decides the state.
    cellState = !s ? 'done' : s.kind === 'mate' ? 'place' : s.kind === 'weld' ? 'weld' : s.kind === 'hold' ? 'hold' : 'flip';
    cellGripper = '';
    for (var i = Math.min(k, steps - 1); i >= 0; i--) {
      if (sequence.steps[i].kind === 'mate' && sequence.steps[i].gripper) { cellGripper = sequence.steps[i].gripper; break; }
    }
    gripperBody.material.color.setHex(gripperColors[cellGripper] || 0x999999);
    pivot.position.copy(pivotOffset(k, frac, steps));
    if (s && s.kind === 'mate') {
      // The gripper rides on the part it carries.
      var p = s.moving[0];
      partObjects[p].holder.updateWorldMatrix(true, false);  // the pose just set, not the last frame's
      var world = partObjects[p].holder.getWorldPosition(new THREE.Vector3())
          .add(partCentres[p].clone().applyQuaternion(pivot.quaternion));
      // Its height as the cell holds it (a turn may stand it on end).
      var held = partObjects[p].bounds.clone().applyMatrix4(
          new THREE.Matrix4().makeRotationFromQuaternion(pivot.quaternion));
      var top = world.z + (held.max.z - held.min.z) / 2;
      gripper.position.set(world.x, world.y, top);
    } else {
      gripper.position.set(-diagonal * 0.6, diagonal * 0.9, floorZ + diagonal * 0.4);
    }
    document.getElementById('cell-state').textContent = 'cell state: ' + cellState + (cellGripper ? ' · gripper: ' + cellGripper : '');
    report.cellState = cellState;
  }

  function setTime(t) {
    var steps = sequence ? sequence.steps.length : 0;
    time = Math.max(0, Math.min(steps, t));
    var k = Math.floor(time), frac = time - k;
    if (k >= steps) { k = steps; frac = 0; }
    var groupOf = {};  // part -> its stuck group
    data.stuck_groups.forEach(function (g, i) { g.forEach(function (p) { groupOf[p] = i; }); });
    witnessMarkers.forEach(function (m) { m.visible = !sequence; });
    partObjects.forEach(function(o, p) {
      if (!sequence && data.fall) {
        // No plan stands: the state where the cheapest plan without the rule falls, the body
        // that falls in red.
        o.holder.visible = data.fall.present.indexOf(p) >= 0;
        o.holder.position.set(0, 0, 0);
        o.material.color.copy(
            new THREE.Color(data.fall.body.indexOf(p) >= 0 ? 0xd0312d : 0xb8bec6));
        o.material.opacity = 1;
        return;
      }
      if (!sequence) {
        o.holder.visible = true;
        o.holder.position.set(0, 0, 0);
        var g = groupOf[p];
        o.material.color.copy(g !== undefined ? groupColor(g) : new THREE.Color(0xb8bec6));
        o.material.opacity = g !== undefined || !data.stuck_groups.length ? 1 : 0.25;
        return;
      }
      o.material.color.copy(color(p));
      o.material.opacity = 1;
      if (sequence.kind === 'motions') {
        o.holder.visible = true;
        o.holder.position.copy(motionOffset(p, k, frac));
        return;
      }
      var line = timeline[p];
      o.holder.visible = k >= line.first;
      var offset = new THREE.Vector3();
      line.mates.forEach(function (m) {
        if (m.step > k) offset.add(m.away);
        else if (m.step === k) offset.add(m.away.clone().multiplyScalar(1 - frac));
      });
      o.holder.position.copy(offset);
    });
    var cell = mode === 'workcell' && sequence && sequence.kind !== 'motions';
    if (cell) positionCell(k, frac, steps);
    // Orientation: the product is shown as the cell holds it at each step; an invert step
    // turns it over about x, a turn on the positioner about x or y.
    pivot.quaternion.copy(currentQuaternion(k, frac, steps));
    pivot.position.set(0, 0, 0);
    if (cell) placeCellObjects(k, frac, steps);
    markers.forEach(function (m) {
      m.visible = k > m.userData.step || (k === m.userData.step && frac > 0);
      var pulse = k === m.userData.step ? 1 + 1.5 * Math.sin(Math.PI * frac) : 1;
      m.scale.set(pulse, pulse, pulse);
    });
    document.getElementById('slider').value = String(time);
    var label = document.getElementById('step-label');
    var current = document.getElementById('current-step');
    if (!sequence || sequence.kind === 'motions') showSupport(-1);
    if (sequence && sequence.kind === 'motions') {
      label.textContent = 'move ' + Math.min(k + 1, steps) + ' / ' + steps;
      current.textContent = k < steps ? sequence.steps[k].text : 'every part apart';
    } else if (sequence) {
      label.textContent = 'step ' + Math.min(k + 1, steps) + ' / ' + steps;
      current.textContent = k < steps ? sequence.steps[k].text : 'assembled';
      var support = showSupport(frac === 0 ? k - 1 : -1);
      if (support) {
        var held = (support.held || []).map(function (p) { return names[p]; });
        current.textContent += ' | after step ' + k +
            ' every part stands' + (held.length ? ', ' + held.join(', ') + ' held by the cell' : '') +
            ' (arrows: the contact forces; sideways margin ' + support.margin.toFixed(2) + ' g)';
      }
    } else {
      label.textContent = '';
      var n = data.stuck_groups.length;
      current.textContent = data.fall ?
          'In red: ' + data.fall.text :
          (n === 1   ? 'The stuck subassembly in red.' :
               n > 1 ? n +
                   ' stuck subassemblies, each in its own colour (the proof lists them in order: red, blue, green, ...).' :
                       '') +
              (witnessMarkers.length ? ' Dots: where their parts meet what blocks them (' +
                       witnessMarkers.length + ').' :
                                       '');
    }
    render();
  }

  function resize() {
    var w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
    }
  }
  function render() {
    resize();
    renderer.render(scene, camera);
  }
  window.addEventListener('resize', render);

  var last = null;
  function tick(now) {
    if (!playing) return;
    if (last !== null) setTime(time + (now - last) / 800);
    last = now;
    if (sequence && time >= sequence.steps.length) { playing = false; playButton.textContent = 'Play'; return; }
    requestAnimationFrame(tick);
  }
  var playButton = document.getElementById('play');
  playButton.addEventListener('click', function () {
    playing = !playing;
    playButton.textContent = playing ? 'Pause' : 'Play';
    if (playing) {
      if (sequence && time >= sequence.steps.length) setTime(0);
      last = null;
      requestAnimationFrame(tick);
    }
  });
  document.getElementById('step-forward').addEventListener('click', function () { setTime(Math.floor(time) + 1); });
  document.getElementById('step-back').addEventListener('click', function () { setTime(Math.ceil(time) - 1); });
  document.getElementById('slider').addEventListener('input', function (e) { setTime(parseFloat(e.target.value)); });

  // Hover: the part's name.
  var raycaster = new THREE.Raycaster();
  var tooltip = document.getElementById('tooltip');
  canvas.addEventListener('pointermove', function (e) {
    var r = canvas.getBoundingClientRect();
    var pointer = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    var hits = raycaster.intersectObjects(partObjects.filter(function (o) { return o.holder.visible; }).map(function (o) { return o.mesh; }));
    if (!hits.length) { tooltip.hidden = true; return; }
    var p = hits[0].object.userData.part;
    tooltip.textContent = names[p] + (data.parts[p].gripper ? '\ngripper: ' + data.parts[p].gripper : '');
    tooltip.style.left = (e.clientX - r.left + 12) + 'px';
    tooltip.style.top = (e.clientY - r.top + 12) + 'px';
    tooltip.hidden = false;
  });
  canvas.addEventListener('pointerleave', function () { tooltip.hidden = true; });

  // ---- ranked sequences ------------------------------------------------------------------
  var ranked = document.getElementById('ranked');
  var select = document.getElementById('sequence-select');
  if (data.ranked.length) {
    var head = el('thead');
    var hr = el('tr');
    ['#', 'cost'].concat(Object.keys(data.ranked[0].terms).map(function (k) { return k.replace(/_/g, ' '); }))
        .concat(['by']).forEach(function (h) { hr.appendChild(el('th', h)); });
    head.appendChild(hr);
    ranked.appendChild(head);
    var body = el('tbody');
    data.ranked.forEach(function (r, i) {
      var tr = el('tr');
      tr.appendChild(el('td', i + 1));
      tr.appendChild(el('td', r.cost));
      Object.keys(r.terms).forEach(function (k) { tr.appendChild(el('td', r.terms[k])); });
      tr.appendChild(el('td', r.origin + (r.optimal ? ' (optimal)' : '')));
      tr.addEventListener('click', function () { selectSequence(i); });
      body.appendChild(tr);
      var option = el('option', (i + 1) + ': cost ' + r.cost);
      option.value = String(i);
      select.appendChild(option);
    });
    ranked.appendChild(body);
  } else {
    // A paragraph across the card (a caption would be as narrow as the empty table).
    var noSequence = el('p', 'No sequence: ' + (data.proof[0] || 'no plan exists.'));
    noSequence.id = 'no-sequence';
    ranked.parentNode.insertBefore(noSequence, ranked);
    var none = el('option', data.motions ? 'none by single moves (the proof)' : 'none');
    none.value = '0';
    select.appendChild(none);
    if (!data.motions) {
      // Nothing to play: the controls say so rather than do nothing.
      ['sequence-select', 'play', 'step-back', 'step-forward', 'slider'].forEach(function(id) {
        var control = document.getElementById(id);
        control.disabled = true;
        control.title = 'No sequence to play: no assembly plan exists';
      });
    }
  }
  if (data.motions) {
    var disassembly =
        el('option',
           'disassembly by partial moves: level ' + data.motions.level + ', ' +
               data.motions.moves.length + ' moves');
    disassembly.value = 'motions';
    select.appendChild(disassembly);
  }
  select.addEventListener('change', function() {
    selectSequence(select.value === 'motions' ? 'motions' : parseInt(select.value, 10));
  });
  function setMode(m) {
    mode = m;
    cellGroup.visible = m === 'workcell';
    document.getElementById('view-mode').value = m;
    if (m !== 'workcell') document.getElementById('cell-state').textContent = '';
    if (m === 'workcell') {
      // Frame the product on its fixture, seen from the tray's side with the inverter beyond:
      // the product is what the view is about (the tray may be far wider than it).
      controls.target.set(0, 0, 0);
      camera.position.set(diagonal * 0.7, -diagonal * 1.7, diagonal * 1.1);
      camera.far = Math.max(camera.far, diagonal * 100);
      camera.updateProjectionMatrix();
    } else {
      camera.position.set(diagonal * 0.9, -diagonal * 1.2, diagonal * 0.8);
      controls.target.set(0, 0, 0);
    }
    controls.update();
    setTime(time);
  }
  document.getElementById('view-mode').addEventListener('change', function (e) { setMode(e.target.value); });

  // ---- liaison graph -------------------------------------------------------------------
  var typeColors = { 'plane-plane': '#1f77b4', 'plane-cylinder': '#2ca02c', 'plane-sphere': '#9467bd', 'cylinder-cylinder': '#ff7f0e',
                     'cone-cone': '#8c564b', 'sphere-sphere': '#e377c2', 'torus-torus': '#17becf', 'other': '#7f7f7f',
                     'declared fit': '#d62728', 'interference': '#111111' };
  var interfering = {};
  data.interferences.forEach(function (p) { interfering[p[0] + ',' + p[1]] = true; });
  var svgNs = 'http://www.w3.org/2000/svg';
  var svg = document.createElementNS(svgNs, 'svg');
  svg.setAttribute('viewBox', '-1.25 -1.15 2.5 2.3');
  var pairType = {};
  var pairArea = {};
  data.contacts.forEach(function (c) {
    var key = c.a + ',' + c.b;
    if (!(key in pairArea) || c.area > pairArea[key]) { pairArea[key] = c.area; pairType[key] = c.type; }
  });
  function at(i) { var a = 2 * Math.PI * i / Math.max(N, 1) - Math.PI / 2; return [Math.cos(a), Math.sin(a)]; }
  // Force-directed (Fruchterman-Reingold from the circle, so the same page every time):
  // touching parts pull together, all parts push apart, and each declared subassembly's parts
  // pull towards one another more strongly, so subassemblies stay together. Past 400 parts
  // (quadratic work) the circle.
  function layoutGraph() {
    var pos = names.map(function (n, i) { return at(i); });
    if (N < 3 || N > 400) return pos;
    var springs = data.liaisons.map(function (l) { return [l[0], l[1], 1]; });
    (data.subassemblies || []).forEach(function (sub) {
      for (var m = 0; m < sub.parts.length; m++) {
        for (var o = m + 1; o < sub.parts.length; o++) springs.push([sub.parts[m], sub.parts[o], 3 / sub.parts.length]);
      }
    });
    var k = Math.sqrt(4 / N), heat = 0.25;
    for (var step = 0; step < 300; step++) {
      var push = pos.map(function (p) { return [-0.05 * p[0] / k, -0.05 * p[1] / k]; });  // a weak pull to the middle
      for (var i = 0; i < N; i++) {
        for (var j = i + 1; j < N; j++) {
          var dx = pos[i][0] - pos[j][0], dy = pos[i][1] - pos[j][1], d2 = Math.max(dx * dx + dy * dy, 1e-6);
          var f = k * k / d2;
          push[i][0] += dx * f; push[i][1] += dy * f;
          push[j][0] -= dx * f; push[j][1] -= dy * f;
        }
      }
      springs.forEach(function (sp) {
        var a = sp[0], b = sp[1], dx = pos[a][0] - pos[b][0], dy = pos[a][1] - pos[b][1];
        var f = sp[2] * Math.sqrt(dx * dx + dy * dy) / k;
        push[a][0] -= dx * f; push[a][1] -= dy * f;
        push[b][0] += dx * f; push[b][1] += dy * f;
      });
      pos.forEach(function (p, i) {
        var len = Math.sqrt(push[i][0] * push[i][0] + push[i][1] * push[i][1]) || 1, move = Math.min(len, heat);
        p[0] += push[i][0] / len * move; p[1] += push[i][1] / len * move;
      });
      heat *= 0.985;
    }
    // Into [-1, 1] both ways, keeping the aspect.
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    pos.forEach(function (p) { for (var c = 0; c < 2; c++) { lo[c] = Math.min(lo[c], p[c]); hi[c] = Math.max(hi[c], p[c]); } });
    var scale = 2 / Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-9);
    return pos.map(function (p) { return [(p[0] - (lo[0] + hi[0]) / 2) * scale, (p[1] - (lo[1] + hi[1]) / 2) * scale]; });
  }
  var graphAt = layoutGraph();
  report.graphPositions = graphAt;
  data.liaisons.forEach(function (l) {
    var a = graphAt[l[0]], b = graphAt[l[1]];
    var line = document.createElementNS(svgNs, 'line');
    line.setAttribute('x1', a[0]); line.setAttribute('y1', a[1]);
    line.setAttribute('x2', b[0]); line.setAttribute('y2', b[1]);
    var key = l[0] + ',' + l[1];
    var type = pairType[key] || (interfering[key] ? 'interference' : 'declared fit');
    line.setAttribute('stroke', typeColors[type] || '#7f7f7f');
    line.setAttribute('stroke-width', '0.012');
    var title = document.createElementNS(svgNs, 'title');
    title.textContent = names[l[0]] + ' \u2013 ' + names[l[1]] + ': ' + type;
    line.appendChild(title);
    svg.appendChild(line);
  });
  names.forEach(function (name, i) {
    var p = graphAt[i];
    var dot = document.createElementNS(svgNs, 'circle');
    dot.setAttribute('cx', p[0]); dot.setAttribute('cy', p[1]); dot.setAttribute('r', N > 60 ? 0.012 : 0.03);
    dot.setAttribute('fill', '#' + color(i).getHexString());
    var title = document.createElementNS(svgNs, 'title');
    title.textContent = name;
    dot.appendChild(title);
    svg.appendChild(dot);
    if (N <= 60) {
      var text = document.createElementNS(svgNs, 'text');
      // Beside the dot, away from the middle.
      var r = Math.sqrt(p[0] * p[0] + p[1] * p[1]) || 1;
      text.setAttribute('x', p[0] + 0.05 * p[0] / r); text.setAttribute('y', p[1] + 0.05 * p[1] / r + 0.02);
      text.setAttribute('font-size', '0.06');
      text.setAttribute('text-anchor', p[0] < -0.1 ? 'end' : p[0] > 0.1 ? 'start' : 'middle');
      text.textContent = name;
      svg.appendChild(text);
    }
  });
  document.getElementById('graph').appendChild(svg);
  // Frame the drawing by what it holds, labels included, so none is cut at the edges.
  try {
    var box = svg.getBBox();
    if (box.width > 0 && box.height > 0) {
      svg.setAttribute('viewBox', [box.x - 0.04, box.y - 0.04, box.width + 0.08, box.height + 0.08].join(' '));
    }
  } catch (e) { /* not laid out (hidden): keep the default frame */ }
  var legend = document.getElementById('graph-legend');
  Object.keys(typeColors).forEach(function (t) {
    var sw = el('span', null, 'legend-swatch');
    sw.style.background = typeColors[t];
    legend.appendChild(sw);
    legend.appendChild(document.createTextNode(t));
  });

  // ---- blocking heatmap ----------------------------------------------------------------
  var heatmap = document.getElementById('heatmap');
  var directionSelect = document.getElementById('direction-select');
  data.directions.forEach(function (d, i) {
    var option = el('option', fmtVec(d));
    option.value = String(i);
    directionSelect.appendChild(option);
  });
  // Rows are movers, columns obstacles, in the same order: each declared subassembly's parts
  // together (in the .anf's order), then the others as the liaison graph reaches them from the
  // first (touching parts side by side); blocks of a subassembly are framed. Up to 200 parts
  // every row is named and the map scrolls in its card; beyond, the pointer names the pair.
  // The diagonal (a part against itself) is shaded and has no entry.
  var order = [], placed = names.map(function () { return false; }), blocks = [];
  (data.subassemblies || []).forEach(function (sub) {
    var start = order.length;
    sub.parts.forEach(function (p) { if (!placed[p]) { placed[p] = true; order.push(p); } });
    if (order.length > start) blocks.push({ name: sub.name, start: start, end: order.length });
  });
  var touching = names.map(function () { return []; });
  data.liaisons.forEach(function (l) { touching[l[0]].push(l[1]); touching[l[1]].push(l[0]); });
  for (var root = 0; root < N; root++) {
    if (placed[root]) continue;
    placed[root] = true;
    for (var queue = [root], q = 0; q < queue.length; q++) {
      order.push(queue[q]);
      touching[queue[q]].slice().sort(function (x, y) { return x - y; }).forEach(function (u) {
        if (!placed[u]) { placed[u] = true; queue.push(u); }
      });
    }
  }
  var cell = N <= 200 ? Math.max(10, Math.floor(480 / Math.max(N, 1))) : Math.max(1, Math.floor(480 / N));
  var labelled = cell >= 9;
  var labelFont = Math.min(12, cell - 1) + 'px system-ui, sans-serif';
  var margin = 0;
  if (labelled) {
    var measure = heatmap.getContext('2d');
    measure.font = labelFont;
    names.forEach(function (n) { margin = Math.max(margin, measure.measureText(n).width); });
    margin = Math.ceil(Math.min(margin, 180)) + 6;
  }
  heatmap.width = heatmap.height = Math.max(margin + cell * N, 1);
  // Past 48 parts the map is not shrunk to its card (its names would be unreadable): it scrolls.
  if (N > 48 && labelled) heatmap.classList.add('full-size');
  // A direction's relation as N + 1 row starts, then each mover's blockers in increasing order,
  // decoded from the page's varints (per mover: its count, then the gaps between its blockers).
  var relation = null;
  function relationOf(d) {
    if (!data.blocking.length) return new Uint32Array(0);
    var bytes = bytesOf(data.blocking[d]), at = 0;
    function varint() {
      var value = 0, shift = 0, b;
      do {
        b = bytes[at++];
        value += (b & 0x7f) * Math.pow(2, shift);
        shift += 7;
      } while (b & 0x80);
      return value;
    }
    var values = [], starts = new Uint32Array(N + 1);
    for (var a = 0; a < N; a++) {
      for (var count = varint(), b = -1, k = 0; k < count; k++) values.push(b += varint());
      starts[a + 1] = values.length;
    }
    var out = new Uint32Array(N + 1 + values.length);
    out.set(starts);
    out.set(values, N + 1);
    return out;
  }
  function blockers(a) { return relation.subarray(N + 1 + relation[a], N + 1 + relation[a + 1]); }
  function blocked(a, b) {
    var row = blockers(a), lo = 0, hi = row.length;
    while (lo < hi) { var mid = (lo + hi) >> 1; if (row[mid] < b) lo = mid + 1; else hi = mid; }
    return lo < row.length && row[lo] === b;
  }
  function fitLabel(ctx, text) {
    if (ctx.measureText(text).width <= margin - 6) return text;
    while (text.length > 1 && ctx.measureText(text + '\u2026').width > margin - 6) text = text.slice(0, -1);
    return text + '\u2026';
  }
  function drawHeatmap() {
    var d = parseInt(directionSelect.value || '0', 10);
    relation = relationOf(d);
    var ctx = heatmap.getContext('2d');
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, heatmap.width, heatmap.height);
    var position = new Array(N);
    order.forEach(function (p, i) { position[p] = i; });
    ctx.fillStyle = '#d8dde3';
    for (var i = 0; i < N; i++) ctx.fillRect(margin + i * cell, margin + i * cell, cell, cell);
    // Only the blocked pairs are drawn: a map of 10,000 parts has 10^8 cells.
    var count = 0;
    ctx.fillStyle = '#1f3a5f';
    for (var a = 0; relation.length && a < N; a++) {
      var row = blockers(a);
      for (var k = 0; k < row.length; k++) {
        if (row[k] === a) continue;
        ctx.fillRect(margin + position[row[k]] * cell, margin + position[a] * cell, cell, cell);
        count++;
      }
    }
    ctx.strokeStyle = '#e07b1f';
    ctx.lineWidth = Math.max(1, cell / 8);
    blocks.forEach(function (k) {
      ctx.strokeRect(margin + k.start * cell, margin + k.start * cell, (k.end - k.start) * cell, (k.end - k.start) * cell);
    });
    var labels = 0;
    if (labelled) {
      ctx.fillStyle = '#1d2329';
      ctx.font = labelFont;
      ctx.textBaseline = 'middle';
      ctx.textAlign = 'right';
      for (var i = 0; i < N; i++) {
        var label = fitLabel(ctx, names[order[i]]);
        ctx.fillText(label, margin - 4, margin + (i + 0.5) * cell);
        ctx.save();
        ctx.translate(margin + (i + 0.5) * cell, margin - 4);
        ctx.rotate(-Math.PI / 2);
        ctx.textAlign = 'left';
        ctx.fillText(label, 0, 0);
        ctx.restore();
        labels += 2;
      }
    }
    document.getElementById('heatmap-count').textContent = count + ' blocked pairs along ' + fmtVec(data.directions[d] || [0, 0, 0]);
    report.heatmapDirection = d;
    report.heatmapCount = count;
    report.heatmapLabels = labels;
    report.heatmapGeometry = { margin: margin, cell: cell, parts: N, order: order, blocks: blocks };
  }
  directionSelect.addEventListener('change', drawHeatmap);
  var heatmapCell = document.getElementById('heatmap-cell');
  var heatmapHint = heatmapCell.textContent, heatmapChosen = heatmapHint;
  // The pair under a pointer event (the canvas may be drawn smaller than its pixels), or null
  // off the cells and on the diagonal.
  function pairAt(e) {
    var r = heatmap.getBoundingClientRect();
    var px = (e.clientX - r.left) * heatmap.width / r.width, py = (e.clientY - r.top) * heatmap.height / r.height;
    var column = Math.floor((px - margin) / cell), row = Math.floor((py - margin) / cell);
    if (row < 0 || column < 0 || row >= N || column >= N || row === column || !relation) return null;
    return { a: order[row], b: order[column] };
  }
  function describe(p) {
    var d = data.directions[parseInt(directionSelect.value, 10)];
    return names[p.a] + (relation.length && blocked(p.a, p.b) ? ' is blocked by ' : ' is not blocked by ') + names[p.b] + ' along ' + fmtVec(d);
  }
  heatmap.addEventListener('mousemove', function (e) {
    var p = pairAt(e);
    heatmapCell.textContent = p ? describe(p) : heatmapChosen;
    heatmap.style.cursor = p ? 'pointer' : 'default';
  });
  heatmap.addEventListener('mouseleave', function () { heatmapCell.textContent = heatmapChosen; });
  heatmap.addEventListener('click', function (e) {
    var p = pairAt(e);
    if (!p) return;
    heatmapChosen = describe(p);
    heatmapCell.textContent = heatmapChosen;
  });

  // ---- start ---------------------------------------------------------------------------
  // For the browser test: how far a part's corner normals are from the nearest axis, and the
  // share of corners whose normal differs from their triangle's (smooth shading).
  report.normalStats = function (i) {
    var normals = partObjects[i].mesh.geometry.attributes.normal.array;
    var positions = partObjects[i].mesh.geometry.attributes.position.array;
    var offAxis = 0, smooth = 0, corners = normals.length / 3;
    for (var c = 0; c < corners; c++) {
      var n = [normals[3 * c], normals[3 * c + 1], normals[3 * c + 2]];
      offAxis = Math.max(offAxis, 1 - Math.max(Math.abs(n[0]), Math.abs(n[1]), Math.abs(n[2])));
      var t = Math.floor(c / 3) * 9, p = function (k, j) { return positions[t + 3 * k + j]; };
      var ux = p(1, 0) - p(0, 0), uy = p(1, 1) - p(0, 1), uz = p(1, 2) - p(0, 2);
      var vx = p(2, 0) - p(0, 0), vy = p(2, 1) - p(0, 1), vz = p(2, 2) - p(0, 2);
      var fx = uy * vz - uz * vy, fy = uz * vx - ux * vz, fz = ux * vy - uy * vx, fl = Math.sqrt(fx * fx + fy * fy + fz * fz) || 1;
      if ((n[0] * fx + n[1] * fy + n[2] * fz) / fl < Math.cos(Math.PI / 180)) smooth++;
    }
    return { offAxis: offAxis, smooth: corners ? smooth / corners : 0 };
  };
  // For the browser test: the share of the view's width and height the product's box spans.
  report.productShare = function () {
    var b = new THREE.Box3().setFromObject(product), ndc = new THREE.Box3();
    camera.updateMatrixWorld();
    [b.min.x, b.max.x].forEach(function (x) { [b.min.y, b.max.y].forEach(function (y) { [b.min.z, b.max.z].forEach(function (z) {
      ndc.expandByPoint(new THREE.Vector3(x, y, z).project(camera));
    }); }); });
    return { width: (Math.min(ndc.max.x, 1) - Math.max(ndc.min.x, -1)) / 2, height: (Math.min(ndc.max.y, 1) - Math.max(ndc.min.y, -1)) / 2 };
  };
  // For the browser test: the witness dots shown, each with its group and where it is on
  // screen, and whether it lies within the product's box.
  report.witnessesShown = function () {
    var b = new THREE.Box3().setFromObject(product).expandByScalar(diagonal * 0.02);
    camera.updateMatrixWorld();
    return witnessMarkers.filter(function (m) { return m.visible; }).map(function (m) {
      var world = m.getWorldPosition(new THREE.Vector3());
      var ndc = world.clone().project(camera);
      return { group: m.userData.witness.group, inside: b.containsPoint(world), x: ndc.x, y: ndc.y };
    });
  };
  report.hideWitnesses = function () { witnessMarkers.forEach(function (m) { m.visible = false; }); render(); };
  report.partColor = function (i) { return '#' + color(i).getHexString(); };
  report.shownColor = function(i) {  // as drawn now, or null when hidden
    return partObjects[i].holder.visible ? '#' + partObjects[i].material.color.getHexString() :
                                           null;
  };
  report.setTime = setTime;
  report.setMode = setMode;
  report.selectSequence = selectSequence;
  report.render = render;
  report.time = function () { return time; };
  report.partOffset = function(i) {
    var v = partObjects[i].holder.position;
    return [v.x, v.y, v.z];
  };
  drawHeatmap();
  selectSequence(0);
  report.ready = true;
})();
