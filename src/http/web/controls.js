// Play/pause, speed and restart: the controls of one spring, as real buttons
// and a select, so that they work with the keyboard and assistive technology.

/** The speeds offered (simulated seconds per second). */
export const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16];

/** The controls inside `box`; `actions` are `toggle()`, `reset()`, `speed(value)`. */
export class PlaybackControls {
  constructor(box, actions) {
    const doc = box.ownerDocument;
    this.play = doc.createElement("button");
    this.play.type = "button";
    this.play.className = "play";
    this.play.addEventListener("click", () => actions.toggle());
    this.reset = doc.createElement("button");
    this.reset.type = "button";
    this.reset.className = "reset";
    this.reset.textContent = "Restart";
    this.reset.addEventListener("click", () => actions.reset());
    const label = doc.createElement("label");
    label.textContent = "Speed ";
    this.select = doc.createElement("select");
    this.select.className = "speed";
    for (const value of SPEEDS) {
      const option = doc.createElement("option");
      option.value = String(value);
      option.textContent = `${value}×`;
      this.select.appendChild(option);
    }
    this.select.addEventListener("change", () => actions.speed(Number(this.select.value)));
    label.appendChild(this.select);
    box.replaceChildren(this.play, this.reset, label);
  }

  /** Show the playing state and the speed (a speed not offered is added to the list). */
  show(playing, speed) {
    this.play.textContent = playing ? "Pause" : "Play";
    this.play.setAttribute("aria-pressed", String(playing));
    if (!Number.isFinite(speed)) return;
    const value = String(speed);
    if (![...this.select.options].some((o) => o.value === value)) {
      const option = this.select.ownerDocument.createElement("option");
      option.value = value;
      option.textContent = `${value}×`;
      this.select.appendChild(option);
    }
    this.select.value = value;
  }
}
