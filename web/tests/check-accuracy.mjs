// node web/tests/check-accuracy.mjs DIR: the viewer's own checks (web/app/js/accuracy-check.js)
// on a folder `pipetrace bench --accuracy` wrote: every field the page uses is there and sound,
// the Pareto flags agree with the numbers, and every image it names exists.
import { readFileSync, existsSync } from "node:fs";
import { join } from "node:path";
import { checkAccuracy, paretoMismatches } from "../app/js/accuracy-check.js";

const dir = process.argv[2];
if (!dir) {
  console.error("usage: node check-accuracy.mjs DIR");
  process.exit(2);
}
const study = checkAccuracy(JSON.parse(readFileSync(join(dir, "accuracy.json"), "utf8")));
const problems = paretoMismatches(study.settings).map((id) => `${id}: its pareto flag disagrees with the numbers`);
const images = [study.reference.image, ...study.settings.flatMap((s) => [s.image, s.errorImage])];
for (const name of images) if (!existsSync(join(dir, name))) problems.push(`${name}: named but not written`);
for (const p of problems) console.error(`not ok ${p}`);
console.log(`check-accuracy: ${study.settings.length} settings, ${images.length} images, ${problems.length} problems`);
process.exit(problems.length ? 1 : 0);
