// The viewer's control panel: title, play/pause, scrub slider, speed, layer toggles, world
// opacity and a colour legend for point sets coloured by a scalar. Plain DOM, no framework.

const VIRIDIS = ['#440154', '#472c7a', '#3b528b', '#2c718e', '#21918c', '#27ad81', '#5cc863', '#aadc32', '#fde725'];

const CSS = `
#voxprm-panel{position:absolute;top:10px;left:10px;max-width:320px;padding:10px 12px;
  font:13px/1.4 system-ui,sans-serif;color:#1b1f24;background:rgba(255,255,255,.88);
  border-radius:6px;box-shadow:0 1px 4px rgba(0,0,0,.25);user-select:none}
#voxprm-panel h1{font-size:15px;margin:0 0 6px}
#voxprm-panel .row{display:flex;align-items:center;gap:6px;margin:4px 0}
#voxprm-panel input[type=range]{flex:1}
#voxprm-panel button{min-width:56px}
#voxprm-panel label{display:block;white-space:nowrap}
#voxprm-panel .count{color:#667}
#voxprm-panel .legend{height:10px;border-radius:2px;margin-top:2px;
  background:linear-gradient(to right,${VIRIDIS.join(',')})}
#voxprm-panel .help{color:#667;font-size:11px;margin-top:6px}
`;

export function buildUi(o) {
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.appendChild(style);

  const panel = document.createElement('div');
  panel.id = 'voxprm-panel';
  document.body.appendChild(panel);
  const add = (parent, tag, props = {}) => {
    const e = document.createElement(tag);
    Object.assign(e, props);
    parent.appendChild(e);
    return e;
  };

  add(panel, 'h1', { textContent: o.title || 'voxprm scene' });

  let playButton = null, slider = null, timeText = null, speedSelect = null;
  if (o.hasPath) {
    const row = add(panel, 'div', { className: 'row' });
    playButton = add(row, 'button', { id: 'voxprm-play', textContent: 'Play' });
    playButton.addEventListener('click', () => (playButton.dataset.playing === '1' ? o.onPause() : o.onPlay()));
    slider = add(row, 'input', { id: 'voxprm-time', type: 'range', min: 0, max: 1000, step: 1, value: 0 });
    slider.addEventListener('input', () => o.onScrub(Number(slider.value) / 1000));
    timeText = add(row, 'span', { className: 'count' });
    const speedRow = add(panel, 'div', { className: 'row' });
    add(speedRow, 'span', { textContent: 'speed' });
    speedSelect = add(speedRow, 'select', { id: 'voxprm-speed' });
    for (const s of [0.25, 0.5, 1, 2, 4]) add(speedSelect, 'option', { value: s, textContent: s + 'x', selected: s === 1 });
    speedSelect.addEventListener('change', () => o.onSpeed(Number(speedSelect.value)));
  }

  const boxes = new Map();
  for (const l of o.layers) {
    const label = add(panel, 'label');
    const box = add(label, 'input', { type: 'checkbox', checked: l.visible });
    box.dataset.layer = l.name;
    box.addEventListener('change', () => o.onToggle(l.name, box.checked));
    add(label, 'span', { textContent: ' ' + l.name + ' ' });
    const unit = { mesh: 'triangles', points: 'points', lines: 'segments', line: 'waypoints', poses: 'poses' }[l.kind];
    if (unit) add(label, 'span', { className: 'count', textContent: `(${l.count} ${unit})` });
    boxes.set(l.name, box);
  }

  if (o.onWorldOpacity) {
    const row = add(panel, 'div', { className: 'row' });
    add(row, 'span', { textContent: 'world opacity' });
    const a = add(row, 'input', { id: 'voxprm-opacity', type: 'range', min: 0, max: 100, step: 1, value: Math.round(o.worldOpacity * 100) });
    a.addEventListener('input', () => o.onWorldOpacity(Number(a.value) / 100));
  }

  for (const set of o.pointSets) {
    if (!set.scalar) continue;
    const div = add(panel, 'div', { className: 'row' });
    div.style.display = 'block';
    add(div, 'div', { textContent: `${set.name}: ${set.scalar.name || 'value'}` });
    add(div, 'div', { className: 'legend' });
    const ends = add(div, 'div', { className: 'row' });
    ends.style.justifyContent = 'space-between';
    add(ends, 'span', { textContent: set.scalar.min.toPrecision(3) });
    add(ends, 'span', { textContent: set.scalar.max.toPrecision(3) });
  }

  add(panel, 'div', {
    className: 'help',
    textContent: 'drag: orbit · right-drag: pan · wheel: zoom · h: hide panel' + (o.hasPath ? ' · space: play/pause' : ''),
  });

  return {
    panelWidth: () => (panel.style.display === 'none' ? 0 : panel.getBoundingClientRect().width + 10),
    toggle() {
      panel.style.display = panel.style.display === 'none' ? '' : 'none';
    },
    showTime(u, duration) {
      if (slider) slider.value = String(Math.round(u * 1000));
      if (timeText) timeText.textContent = (u * duration).toFixed(1) + ' s';
    },
    showPlaying(on) {
      if (!playButton) return;
      playButton.dataset.playing = on ? '1' : '0';
      playButton.textContent = on ? 'Pause' : 'Play';
    },
    showSpeed(s) {
      if (speedSelect) speedSelect.value = String(s);
    },
    showVisible(name, on) {
      const b = boxes.get(name);
      if (b) b.checked = on;
    },
  };
}
