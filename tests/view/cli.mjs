// The view test clients' command line: `node CLIENT.mjs URL [--name value | --flag]...`.
const args = process.argv.slice(2);
export const url = args[0];
/** The value after `name`, or `dflt` when the option is absent. */
export const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i > 0 ? args[i + 1] : dflt;
};
/** Whether the flag `name` is present. */
export const flag = (name) => args.includes(name);
