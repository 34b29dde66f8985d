// The run report's 3D view (docs/scheme.md, "The run report"). (evomotion report) inlines this
// file after three.js r111, its GLTFLoader and OrbitControls (Debian's libjs-three), and the
// best motion as base64 GLB in <script id="motion-data">. It plays the glTF's one animation
// with play/pause, a scrub bar and a speed choice; the camera follows the figure's root.
// window.evomotionReport tells a test when the view is ready and what it shows;
// window.evomotionReport.load(BASE64) replaces the motion with another GLB (the archive
// report's cells), state.loads counting the motions shown.
(function () {
  'use strict';
  var state = { ready: false, error: null, playing: true, time: 0, duration: 0, frames: 0, loads: 0 };
  window.evomotionReport = state;
  var data = document.getElementById('motion-data');
  var view = document.getElementById('view');
  if (!data || !view) return;
  function fail(message) {
    state.error = message;
    var p = document.createElement('p');
    p.className = 'error';
    p.textContent = 'The 3D view cannot be shown: ' + message;
    view.appendChild(p);
  }
  if (!window.THREE || !THREE.GLTFLoader || !THREE.OrbitControls) {
    fail('three.js is missing from this report.');
    return;
  }
  function decode(base64) {
    var text = atob(base64.replace(/\s+/g, ''));
    var bytes = new Uint8Array(text.length);
    for (var i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    return bytes;
  }

  var canvas = document.getElementById('canvas');
  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true });
  } catch (e) {
    fail('this browser offers no WebGL (' + e.message + ').');
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.gammaOutput = true;  // r111: glTF colours are linear; show them as sRGB
  renderer.gammaFactor = 2.2;
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde3ea);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 0.55));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(3, 10, 4);
  scene.add(sun);
  // The floor: 1 m squares in two shades of the viewer's ground colour with a darker line at
  // each edge, drawn as a texture (triangles) rather than a GridHelper, whose 1-pixel lines
  // SwiftShader (headless Chromium) did not draw over 400 x 400 m. The texture is 2 x 2
  // squares of 64 texels each, mipmapped (sharp near the camera, an even shade far away).
  var squares = document.createElement('canvas');
  squares.width = 128;
  squares.height = 128;
  var sq = squares.getContext('2d');
  sq.fillStyle = '#a3ad9f';
  sq.fillRect(0, 0, 128, 128);
  sq.fillStyle = '#8e9888';
  sq.fillRect(0, 0, 64, 64);
  sq.fillRect(64, 64, 64, 64);
  sq.fillStyle = '#6d7968';
  [0, 63, 64, 127].forEach(function (k) { sq.fillRect(k, 0, 1, 128); sq.fillRect(0, k, 128, 1); });
  var floorTexture = new THREE.CanvasTexture(squares);
  floorTexture.wrapS = floorTexture.wrapT = THREE.RepeatWrapping;
  floorTexture.repeat.set(200, 200);
  floorTexture.minFilter = THREE.LinearMipmapLinearFilter;
  floorTexture.encoding = THREE.sRGBEncoding;
  floorTexture.anisotropy = renderer.capabilities.getMaxAnisotropy();
  var floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(400, 400),
                             new THREE.MeshLambertMaterial({ map: floorTexture }));
  floor.rotation.x = -Math.PI / 2;
  scene.add(floor);
  state.floorSquare = 1;  // metres: what the caption under the view says
  var camera = new THREE.PerspectiveCamera(40, 16 / 9, 0.05, 500);
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.enableDamping = false;

  var play = document.getElementById('play');
  var scrub = document.getElementById('scrub');
  var clock = document.getElementById('clock');
  var speed = document.getElementById('speed');
  var mixer = null, root = null, last = null, follow = new THREE.Vector3();
  var shown = [];  // what the current motion added to the scene: its glTF scene and trail

  function resize() {
    var w = view.clientWidth, h = Math.round(w * 9 / 16);
    renderer.setSize(w, h, false);
    canvas.style.width = w + 'px';
    canvas.style.height = h + 'px';
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', resize);
  resize();

  function show(t) {
    state.time = t;
    mixer.setTime(t);
    scrub.value = String(t);
    clock.textContent = t.toFixed(2) + ' s / ' + state.duration.toFixed(2) + ' s';
    // Follow the root: move camera and target by the root's displacement.
    var p = new THREE.Vector3();
    root.getWorldPosition(p);
    var d = p.clone().sub(follow);
    camera.position.add(d);
    controls.target.add(d);
    follow.copy(p);
    controls.update();
  }

  function setPlaying(on) {
    state.playing = on;
    play.textContent = on ? 'Pause' : 'Play';
    last = null;
  }

  // Draw only when something changed: a new time while playing, a scrub, a camera move.
  var dirty = true;
  controls.addEventListener('change', function () { dirty = true; });
  function tick(now) {
    requestAnimationFrame(tick);
    if (mixer && state.playing) {
      if (last !== null) {
        var t = state.time + (now - last) / 1000 * Number(speed.value);
        show(state.duration > 0 ? t % state.duration : 0);
        dirty = true;
      }
      last = now;
    }
    if (dirty) {
      renderer.render(scene, camera);
      dirty = false;
    }
  }

  play.addEventListener('click', function () { if (mixer) setPlaying(!state.playing); });
  scrub.addEventListener('input', function () {
    if (!mixer) return;
    setPlaying(false);
    show(Number(scrub.value));
    dirty = true;
  });
  window.addEventListener('resize', function () { dirty = true; });
  var ticking = false;

  function load(base64) {
    state.ready = false;
    new THREE.GLTFLoader().parse(decode(base64).buffer, '', function (gltf) {
    shown.forEach(function (o) { scene.remove(o); });
    shown = [gltf.scene];
    scene.add(gltf.scene);
    var clip = gltf.animations[0];
    mixer = new THREE.AnimationMixer(gltf.scene);
    if (clip) mixer.clipAction(clip).play();
    state.duration = clip ? clip.duration : 0;
    state.frames = clip && clip.tracks.length ? clip.tracks[0].times.length : 1;
    root = gltf.scene.children[0];
    // The root's path on the floor (or the beam): the root joint node's keyed positions.
    var track = clip && clip.tracks.filter(function (k) { return k.name === root.name + '.position'; })[0];
    gltf.scene.updateMatrixWorld(true);
    var beam = gltf.scene.getObjectByName('beam');
    var trailY = beam ? new THREE.Box3().setFromObject(beam).max.y + 0.004 : 0.004;
    if (track) {
      var pts = [];
      for (var k = 0; k < track.times.length; ++k)
        pts.push(new THREE.Vector3(track.values[3 * k], trailY, track.values[3 * k + 2]));
      var line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
                                new THREE.LineBasicMaterial({ color: 0x1f3a93 }));
      scene.add(line);
      shown.push(line);
      // The start: a red ring (0.35 to 0.5 m) on the floor around the root's first position.
      var mark = new THREE.Mesh(new THREE.RingBufferGeometry(0.35, 0.5, 48),
                                new THREE.MeshBasicMaterial({ color: 0xd0312d }));
      mark.rotation.x = -Math.PI / 2;
      mark.position.set(track.values[0], trailY - 0.002, track.values[2]);
      scene.add(mark);
      shown.push(mark);
      state.start = [track.values[0], track.values[2]];
    }
    mixer.setTime(0);
    gltf.scene.updateMatrixWorld(true);
    var box = new THREE.Box3().setFromObject(root);
    var size = box.getSize(new THREE.Vector3()).length();
    root.getWorldPosition(follow);
    controls.target.copy(follow);
    camera.position.copy(follow).add(new THREE.Vector3(0.9, 0.5, 0.8).multiplyScalar(Math.max(size, 1) * 1.3));
    controls.update();
    scrub.max = String(state.duration);
    scrub.step = String(state.frames > 1 ? state.duration / (state.frames - 1) : 0.01);
    scrub.disabled = false;
    play.disabled = false;
    state.time = 0;
    show(0);
    dirty = true;
    state.loads += 1;
    state.ready = true;
    if (!ticking) {
      ticking = true;
      requestAnimationFrame(tick);
    }
    }, function (e) {
      console.error(e);
      fail('the motion could not be read (' + (e && e.message ? e.message : e) + ').');
    });
  }
  state.load = load;
  load(data.textContent);
})();
