// A Vicon Nexus "Trajectories" CSV (the project's trial format) as a Sequence
// of the HTTP/JSON API: rate, marker names, frames and positions in metres
// (empty cells, gaps, as NaN). Throws an Error naming the line.
export function viconCsvToSequence(text, id) {
  const lines = text.replace(/^\uFEFF/, '').split(/\r?\n/);
  if (lines.length < 6 || lines[0].split(',')[0].trim() !== 'Trajectories') {
    throw new Error('line 1 is not "Trajectories" (a Vicon Nexus trajectories CSV)');
  }
  const rate = parseFloat(lines[1].split(',')[0]);
  if (!(rate > 0)) throw new Error('line 2 is not a frame rate');
  const namesRow = lines[2].split(',');
  const names = [];
  for (let c = 2; c < namesRow.length; c += 3) if (namesRow[c].trim()) names.push(namesRow[c].trim());
  const unit = (lines[4].split(',')[2] || '').trim();
  const scale = unit === 'mm' ? 0.001 : 1;
  const positions = [];
  let frames = 0;
  for (let i = 5; i < lines.length && lines[i].trim() !== ''; ++i) {
    const cells = lines[i].split(',').slice(2, 2 + 3 * names.length);
    for (let k = 0; k < 3 * names.length; ++k) {
      const cell = (cells[k] || '').trim();
      const v = cell === '' ? NaN : Number(cell) * scale;
      if (cell !== '' && !Number.isFinite(v)) throw new Error('line ' + (i + 1) + ' has a value that is not a number');
      positions.push(Number.isNaN(v) ? 'NaN' : v);
    }
    ++frames;
  }
  if (frames === 0) throw new Error('no frames');
  return { id, frameRateHz: rate, markerNames: names, frames, positions };
}

// Motion `m` of a GenerateResponse as a Vicon CSV (millimetres, as Nexus writes).
export function sequenceToViconCsv(sequence) {
  const names = sequence.markerNames;
  const rows = ['Trajectories', String(sequence.frameRateHz),
                ',,' + names.map((n) => n + ',,').join('').replace(/,+$/, ''),
                'Frame,Sub Frame,' + names.map(() => 'X,Y,Z').join(','),
                ',,' + names.map(() => 'mm,mm,mm').join(',')];
  const width = names.length * 3;
  for (let f = 0; f < sequence.frames; ++f) {
    const values = sequence.positions.slice(f * width, (f + 1) * width).map((v) => (Number(v) * 1000).toFixed(3));
    rows.push((f + 1) + ',0,' + values.join(','));
  }
  return rows.join('\n') + '\n';
}
