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
