// The utexgen tileset viewer: loads ../3dtiles/tileset.json, shows the nodes whose screen-space
// error is below the limit (refine REPLACE: a node gives way to its children once all of them
// are loaded), loads what the camera needs as it moves, and colours by photo, tile or photo patch.
// URL options: ?colour=texture|tile|photo&error=PIXELS.
(function () {
  'use strict';

  // Distinct flat colours, by tile (FNV-1a of the id) and by photo index.
  var PALETTE = [0xe6194b, 0x3cb44b, 0xffe119, 0x4363d8, 0xf58231, 0x911eb4,
                 0x46f0f0, 0xf032e6, 0xbcf60c, 0xfabebe, 0x008080, 0xe6beff];
  var UNTEXTURED = 0x808080;
  var MAX_LOADS = 4;

  var params = new URLSearchParams(window.location.search);
  var state = {
    colour: params.get('colour') || 'texture',
    maxError: parseFloat(params.get('error')) || window.UTEXGEN_MAX_ERROR || 16,
    loads: 0, loaded: 0, failed: 0, bytes: 0, queue: [], nodes: 0, shown: 0
  };
  var statusLine = document.getElementById('status');
  var framePending = false;
  // What to show is decided at once, so that loads start without waiting for a frame; the
  // frame itself is drawn on demand only (an idle page costs nothing).
  function changed() {
    update();
    if (!framePending) { framePending = true; requestAnimationFrame(frame); }
  }
  // The light beside the status: amber while loading, green once every wanted node is shown, red
  // after a failure (also what the browser test looks for in its screenshot).
  var light = document.getElementById('light');
  function setStatus(text) {
    statusLine.textContent = text;
    document.title = 'utexgen viewer: ' + text;
    light.className = text.indexOf('error') === 0 ? 'error' : text.indexOf('ready') === 0 ? 'ready' : '';
  }
  window.addEventListener('error', function (e) { state.failed++; setStatus('error: ' + e.message); });

  function hashColour(text) {
    var h = 0x811c9dc5;
    for (var i = 0; i < text.length; i++) { h ^= text.charCodeAt(i); h = Math.imul(h, 16777619) >>> 0; }
    return PALETTE[h % PALETTE.length];
  }
  // Everything is drawn unlit and without colour conversion: texels and palette entries (sRGB
  // bytes) reach the screen as they are.
  function screenColour(hex) { return new THREE.Color(hex); }

  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.setClearColor(0x1e2630);
  document.body.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.0));
  var camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.1, 1e7);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', function () { changed(); });
  window.addEventListener('resize', function () {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    changed();
  });
  var loader = new THREE.GLTFLoader();

  // The tileset's frame is z up, three.js is y up: (x, y, z) -> (x, z, -y). glTF content is
  // already y up (3D Tiles would rotate it into z up, this rotates it back), so it goes in as is.
  function toView(x, y, z) { return new THREE.Vector3(x, z, -y); }

  function makeNode(json, base) {
    var b = json.boundingVolume.box;
    var centre = toView(b[0], b[1], b[2]);
    var half = toView(Math.abs(b[3]) + Math.abs(b[6]) + Math.abs(b[9]), Math.abs(b[4]) + Math.abs(b[7]) + Math.abs(b[10]),
                      Math.abs(b[5]) + Math.abs(b[8]) + Math.abs(b[11]));
    half.set(Math.abs(half.x), Math.abs(half.y), Math.abs(half.z));
    var node = {
      box: new THREE.Box3(centre.clone().sub(half), centre.clone().add(half)),
      error: json.geometricError,
      url: json.content ? new URL(json.content.uri, base).href : null,
      children: [], object: null, loading: false
    };
    state.nodes++;
    (json.children || []).forEach(function (c) { node.children.push(makeNode(c, base)); });
    return node;
  }

  function applyColour(node) {
    if (!node.object) return;
    node.object.traverse(function (o) {
      if (!o.isMesh) return;
      if (!o.userData.photoMaterial) {
        // Photogrammetry texture carries its own light: shown unlit.
        var src = o.material;
        if (src.map) { src.map.encoding = THREE.LinearEncoding; src.map.needsUpdate = true; }
        o.userData.photoMaterial = new THREE.MeshBasicMaterial({ map: src.map || null, color: src.map ? 0xffffff : screenColour(UNTEXTURED) });
      }
      var tile = o.name || (o.parent && o.parent.name) || '';
      if (state.colour === 'tile') {
        o.material = new THREE.MeshBasicMaterial({ color: screenColour(hashColour(tile)) });
      } else if (state.colour === 'photo') {
        var geometry = o.geometry;
        if (!geometry.getAttribute('color')) {
          var views = geometry.getAttribute('_view');
          var colours = new Float32Array(geometry.getAttribute('position').count * 3);
          var c;
          for (var i = 0; i < colours.length / 3; i++) {
            var v = views ? Math.round(views.getX(i)) : -1;
            c = screenColour(v < 0 ? UNTEXTURED : PALETTE[v % PALETTE.length]);
            colours[3 * i] = c.r; colours[3 * i + 1] = c.g; colours[3 * i + 2] = c.b;
          }
          geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
        }
        o.material = new THREE.MeshBasicMaterial({ vertexColors: THREE.VertexColors });
      } else {
        o.material = o.userData.photoMaterial;
      }
    });
  }

  function pump() {
    while (state.loads < MAX_LOADS && state.queue.length > 0) {
      var node = state.queue.shift();
      state.loads++;
      load(node);
    }
  }

  function request(node) {
    if (node.object || node.loading || !node.url) return;
    node.loading = true;
    state.queue.push(node);
  }

  function load(node) {
    fetch(node.url).then(function (response) {
      if (!response.ok) throw new Error(node.url + ': HTTP ' + response.status);
      return response.arrayBuffer();
    }).then(function (data) {
      state.bytes += data.byteLength;
      return new Promise(function (resolve, reject) { loader.parse(data, '', resolve, reject); });
    }).then(function (gltf) {
      node.object = gltf.scene;
      node.object.visible = false;
      scene.add(node.object);
      applyColour(node);
      state.loaded++;
    }).catch(function (e) {
      state.failed++;
      console.error('utexgen viewer: cannot load ' + node.url + ': ' + e);
    }).then(function () {
      state.loads--;
      node.loading = false;
      changed();
      pump();
    });
  }

  var frustum = new THREE.Frustum();
  var projection = new THREE.Matrix4();
  function screenError(node) {
    var distance = Math.max(node.box.distanceToPoint(camera.position), 1e-6);
    var height = renderer.domElement.height;
    return node.error * height / (2 * distance * Math.tan(THREE.MathUtils ? THREE.MathUtils.degToRad(camera.fov / 2) : camera.fov * Math.PI / 360));
  }

  // Marks the nodes to show; returns false when the node itself cannot be shown yet.
  function select(node, shown) {
    if (!frustum.intersectsBox(node.box)) return true;
    if (!node.object) { request(node); return false; }
    var refine = node.children.length > 0 && screenError(node) > state.maxError;
    if (refine) {
      var ready = true;
      node.children.forEach(function (c) {
        if (!frustum.intersectsBox(c.box)) return;
        if (!c.object) { request(c); ready = false; }
      });
      if (ready) {
        var below = [];
        var complete = node.children.every(function (c) { return select(c, below); });
        if (complete) { below.forEach(function (n) { shown.push(n); }); return true; }
      }
    }
    shown.push(node);
    return true;
  }

  var root = null, all = [];
  function update() {
    if (!root) return;
    camera.updateMatrixWorld();
    projection.multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
    frustum.setFromMatrix(projection);
    var shown = [];
    select(root, shown);
    all.forEach(function (n) { if (n.object) n.object.visible = false; });
    shown.forEach(function (n) { n.object.visible = true; });
    state.shown = shown.length;
    pump();
    var idle = state.loads === 0 && state.queue.length === 0;
    if (state.failed > 0) setStatus('error: ' + state.failed + ' failure(s), see the console');
    else setStatus((idle ? 'ready' : 'loading') + ': ' + state.shown + ' of ' + state.nodes + ' nodes shown, ' +
                   state.loaded + ' loaded, ' + (state.bytes / 1048576).toFixed(1) + ' MiB');
  }

  function frame() {
    framePending = false;
    renderer.render(scene, camera);
  }

  document.querySelectorAll('input[name=colour]').forEach(function (input) {
    input.checked = input.value === state.colour;
    input.addEventListener('change', function () {
      state.colour = input.value;
      all.forEach(applyColour);
      changed();
    });
  });
  var errorInput = document.getElementById('max-error');
  errorInput.value = state.maxError;
  errorInput.addEventListener('change', function () {
    var v = parseFloat(errorInput.value);
    if (v > 0) { state.maxError = v; changed(); }
  });

  var tilesetUrl = new URL('../3dtiles/tileset.json', window.location.href).href;
  fetch(tilesetUrl).then(function (response) {
    if (!response.ok) throw new Error(tilesetUrl + ': HTTP ' + response.status);
    return response.json();
  }).then(function (tileset) {
    if (!tileset.asset || tileset.asset.version !== '1.1') throw new Error('not a 3D Tiles 1.1 tileset');
    root = makeNode(tileset.root, tilesetUrl);
    (function collect(n) { all.push(n); n.children.forEach(collect); })(root);
    // From above and to the south, looking at the centre of the whole scene.
    var centre = root.box.getCenter(new THREE.Vector3());
    var size = root.box.getSize(new THREE.Vector3());
    var radius = 0.5 * Math.max(size.x, size.z, 1e-3);
    var distance = radius / Math.tan(camera.fov * Math.PI / 360) * 1.1;
    camera.position.set(centre.x, centre.y + distance * 0.94, centre.z + distance * 0.34);
    camera.near = distance / 1000;
    camera.far = distance * 10;
    camera.updateProjectionMatrix();
    controls.target.copy(centre);
    controls.update();
    changed();
  }).catch(function (e) {
    state.failed++;
    console.error('utexgen viewer: ' + e);
    setStatus('error: ' + e);
  });
})();
