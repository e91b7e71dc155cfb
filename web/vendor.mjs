// Copies the browser files of the npm dependencies into vendor/ (not committed), from
// where `rattle serve` serves them with the page. Run by `npm ci` / `npm install`.
import { copyFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const files = [
  ['node_modules/uplot/dist/uPlot.esm.js', 'uPlot.esm.js'],
  ['node_modules/uplot/dist/uPlot.min.css', 'uPlot.min.css'],
  ['node_modules/uplot/LICENSE', 'uPlot.LICENSE'],
];
mkdirSync(join(here, 'vendor'), { recursive: true });
for (const [from, to] of files) copyFileSync(join(here, from), join(here, 'vendor', to));
console.log(`vendor/: ${files.map(([, to]) => to).join(', ')}`);
