// Play/pause, speed and restart: the controls of one spring, as real buttons
// and a select, so that they work with the keyboard, a mouse, a finger and
// assistive technology. The play/pause button is always there (WCAG 2.2.2:
// whatever moves on its own can be paused, with or without a keyboard);
// restart and speed come with the element's `controls` attribute.

/** The speeds offered (simulated seconds per second). */
export const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16];

/**
 * The controls: the play/pause button into `bar`, restart and speed into
 * `extras`; `actions` are `toggle()`, `reset()`, `speed(value)`.
 */
export class PlaybackControls {
  constructor(bar, extras, actions) {
    const doc = bar.ownerDocument;
    // Its label says what a press does ("Pause" while playing). The label
    // changes, so it carries no aria-pressed: a toggle's name must not change
    // with its state, or "Pause, pressed" would be read.
    this.play = doc.createElement("button");
    this.play.type = "button";
    this.play.className = "play";
    this.play.setAttribute("part", "play");
    this.play.setAttribute("aria-keyshortcuts", "Space K");
    this.play.addEventListener("click", () => actions.toggle());
    this.reset = doc.createElement("button");
    this.reset.type = "button";
    this.reset.className = "reset";
    this.reset.textContent = "Restart";
    this.reset.setAttribute("aria-keyshortcuts", "R");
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
    bar.prepend(this.play);
    extras.replaceChildren(this.reset, label);
  }

  /** Show the playing state and the speed (a speed not offered is added to the list). */
  show(playing, speed) {
    this.play.textContent = playing ? "Pause" : "Play";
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
