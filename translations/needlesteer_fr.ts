<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="fr_FR">
<context>
    <name>main</name>
    <message>
        <source>Planning and guidance of robotic flexible-needle insertion.</source>
        <translation>Planification et guidage de l&apos;insertion robotisée d&apos;une aiguille flexible.</translation>
    </message>
    <message>
        <source>Open the demo case at start: the phantom imported, segmented, meshed and planned.</source>
        <translation>Ouvrir le cas de démonstration au démarrage : le fantôme importé, segmenté, maillé et planifié.</translation>
    </message>
    <message>
        <source>Render the window, save it as PNG to &lt;file&gt; and quit.</source>
        <translation>Afficher la fenêtre, l&apos;enregistrer en PNG dans &lt;file&gt; et quitter.</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::ArCameraPane</name>
    <message>
        <source>Open video…</source>
        <translation>Ouvrir une vidéo…</translation>
    </message>
    <message>
        <source>Play a video file (the AR view without a connected camera)</source>
        <translation>Lire un fichier vidéo (la vue RA sans caméra connectée)</translation>
    </message>
    <message>
        <source>The camera&apos;s index (0: the first camera the system knows)</source>
        <translation>L&apos;indice de la caméra (0 : la première caméra connue du système)</translation>
    </message>
    <message>
        <source>Open camera</source>
        <translation>Ouvrir la caméra</translation>
    </message>
    <message>
        <source>Show the live video of the camera with this index</source>
        <translation>Afficher la vidéo en direct de la caméra de cet indice</translation>
    </message>
    <message>
        <source>Calibration…</source>
        <translation>Étalonnage…</translation>
    </message>
    <message>
        <source>Load the camera&apos;s intrinsic calibration (OpenCV YAML, as calibrate-camera writes)</source>
        <translation>Charger l&apos;étalonnage intrinsèque de la caméra (YAML OpenCV, tel que l&apos;écrit calibrate-camera)</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Lecture</translation>
    </message>
    <message>
        <source>Load a camera calibration</source>
        <translation>Charger un étalonnage de caméra</translation>
    </message>
    <message>
        <source>Camera calibrations (*.yml *.yaml *.xml);;All files (*)</source>
        <translation>Étalonnages de caméra (*.yml *.yaml *.xml);;Tous les fichiers (*)</translation>
    </message>
    <message>
        <source>Open a video</source>
        <translation>Ouvrir une vidéo</translation>
    </message>
    <message>
        <source>Videos (*.avi *.mp4 *.mkv *.mov *.mjpg);;All files (*)</source>
        <translation>Vidéos (*.avi *.mp4 *.mkv *.mov *.mjpg);;Tous les fichiers (*)</translation>
    </message>
    <message>
        <source>There is no video to step through: open a file or a camera.</source>
        <translation>Aucune vidéo à parcourir image par image : ouvrez un fichier ou une caméra.</translation>
    </message>
    <message>
        <source>Only a video file can show a chosen frame.</source>
        <translation>Seul un fichier vidéo peut afficher une image choisie.</translation>
    </message>
    <message>
        <source>The video &apos;%1&apos; gives no frame here.</source>
        <translation>La vidéo « %1 » ne fournit aucune image à cet endroit.</translation>
    </message>
    <message>
        <source>Camera calibration: %1</source>
        <translation>Étalonnage de la caméra : %1</translation>
    </message>
    <message>
        <source>Camera pose: the rotation and translation must be finite.</source>
        <translation>Pose de la caméra : la rotation et la translation doivent être finies.</translation>
    </message>
    <message>
        <source>Camera pose: the calibration does not fit the video&apos;s frame size.</source>
        <translation>Pose de la caméra : l&apos;étalonnage ne correspond pas à la taille d&apos;image de la vidéo.</translation>
    </message>
    <message>
        <source>Camera pose: load the camera&apos;s calibration first.</source>
        <translation>Pose de la caméra : chargez d&apos;abord l&apos;étalonnage de la caméra.</translation>
    </message>
    <message>
        <source>No overlay: load the camera&apos;s calibration.</source>
        <translation>Pas de superposition : chargez l&apos;étalonnage de la caméra.</translation>
    </message>
    <message>
        <source>No overlay: the calibration is for %1 × %2 px, the video is %3 × %4 px.</source>
        <translation>Pas de superposition : l&apos;étalonnage vaut pour %1 × %2 px, la vidéo fait %3 × %4 px.</translation>
    </message>
    <message>
        <source>No overlay: set the camera&apos;s pose or estimate it from markers.</source>
        <translation>Pas de superposition : définissez la pose de la caméra ou estimez-la à partir des marqueurs.</translation>
    </message>
    <message>
        <source>%1 × %2 px</source>
        <translation>%1 × %2 px</translation>
    </message>
    <message>
        <source>%1 frames/s</source>
        <translation>%1 images/s</translation>
    </message>
    <message>
        <source>no video</source>
        <translation>pas de vidéo</translation>
    </message>
    <message>
        <source>calibration</source>
        <translation>étalonnage</translation>
    </message>
    <message>
        <source>%1 (made at %2 × %3 px, scaled)</source>
        <translation>%1 (établi à %2 × %3 px, mis à l&apos;échelle)</translation>
    </message>
    <message>
        <source>no calibration</source>
        <translation>pas d&apos;étalonnage</translation>
    </message>
    <message>
        <source>pose from %1 markers: RMS %2 px (max %3 px)</source>
        <translation>pose à partir de %1 marqueurs : RMS %2 px (max. %3 px)</translation>
    </message>
    <message>
        <source>pose set</source>
        <translation>pose définie</translation>
    </message>
    <message>
        <source>no pose</source>
        <translation>pas de pose</translation>
    </message>
    <message>
        <source>No frame</source>
        <translation>Pas d&apos;image</translation>
    </message>
    <message>
        <source>Frame %1 of %2 · %3 s</source>
        <translation>Image %1 sur %2 · %3 s</translation>
    </message>
    <message>
        <source>Frame %1 · %2 s</source>
        <translation>Image %1 · %2 s</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>No video: open a video file or a camera.</source>
        <translation>Pas de vidéo : ouvrez un fichier vidéo ou une caméra.</translation>
    </message>
    <message>
        <source>Pose from markers…</source>
        <translation>Pose par les marqueurs…</translation>
    </message>
    <message>
        <source>The camera&apos;s pose from markers seen in the image: a text file with one marker per line, x y z (mm, world) u v (px); at least 4</source>
        <translation>La pose de la caméra à partir de marqueurs vus dans l&apos;image : un fichier texte avec un marqueur par ligne, x y z (mm, monde) u v (px) ; au moins 4</translation>
    </message>
    <message>
        <source>Load marker correspondences</source>
        <translation>Charger les correspondances des marqueurs</translation>
    </message>
    <message>
        <source>Marker correspondences (*.txt *.csv);;All files (*)</source>
        <translation>Correspondances des marqueurs (*.txt *.csv);;Tous les fichiers (*)</translation>
    </message>
    <message>
        <source>Marker correspondences: cannot read %1</source>
        <translation>Correspondances des marqueurs : impossible de lire %1</translation>
    </message>
    <message>
        <source>Marker correspondences: %1, line %2 is not x y z (mm) u v (px)</source>
        <translation>Correspondances des marqueurs : %1, la ligne %2 n&apos;est pas x y z (mm) u v (px)</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::ArCameraView</name>
    <message>
        <source>Top</source>
        <translation>Dessus</translation>
    </message>
    <message>
        <source>Front</source>
        <translation>Face</translation>
    </message>
    <message>
        <source>Trajectory</source>
        <translation>Trajectoire</translation>
    </message>
    <message>
        <source>The planned path from the entry to the target</source>
        <translation>Le trajet planifié, de l&apos;entrée à la cible</translation>
    </message>
    <message>
        <source>Needle</source>
        <translation>Aiguille</translation>
    </message>
    <message>
        <source>The simulated needle</source>
        <translation>L&apos;aiguille simulée</translation>
    </message>
    <message>
        <source>Foam outline</source>
        <translation>Contour de la mousse</translation>
    </message>
    <message>
        <source>The outline of the deformed foam</source>
        <translation>Le contour de la mousse déformée</translation>
    </message>
    <message>
        <source>Stress</source>
        <translation>Contrainte</translation>
    </message>
    <message>
        <source>Von Mises stress, blue (low) to red (high)</source>
        <translation>Contrainte de von Mises, du bleu (faible) au rouge (élevée)</translation>
    </message>
    <message>
        <source>Play/Pause both</source>
        <translation>Lecture/pause des deux</translation>
    </message>
    <message>
        <source>Play or pause both cameras</source>
        <translation>Lire ou mettre en pause les deux caméras</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::GuidePanel</name>
    <message>
        <source>Live insertion along the planned path: the inverse controller drives the simulated foam (and the robot, when it is inserting). Everything is recorded.</source>
        <translation>Insertion en direct le long du trajet planifié : le contrôleur inverse pilote la mousse simulée (et le robot, lorsqu&apos;il est en insertion). Tout est enregistré.</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>Démarrer</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>Arrêter</translation>
    </message>
    <message>
        <source>Start a live insertion of the planned path (recorded)</source>
        <translation>Démarrer une insertion en direct du trajet planifié (enregistrée)</translation>
    </message>
    <message>
        <source>Hold: no new command, the needle stays where it is</source>
        <translation>Maintien : aucune nouvelle commande, l&apos;aiguille reste où elle est</translation>
    </message>
    <message>
        <source>End the insertion here</source>
        <translation>Terminer l&apos;insertion ici</translation>
    </message>
    <message>
        <source>Send the commands to the robot while it is inserting</source>
        <translation>Envoyer les commandes au robot pendant qu&apos;il est en insertion</translation>
    </message>
    <message>
        <source>Cannot create the recordings folder %1</source>
        <translation>Impossible de créer le dossier des enregistrements %1</translation>
    </message>
    <message>
        <source>The insertion could not start: %1</source>
        <translation>L&apos;insertion n&apos;a pas pu démarrer : %1</translation>
    </message>
    <message>
        <source>Recording to %1</source>
        <translation>Enregistrement dans %1</translation>
    </message>
    <message>
        <source>Command %1 · depth &lt;b&gt;%2 mm&lt;/b&gt; · tip error &lt;b&gt;%3 mm&lt;/b&gt; · %4 frames/s</source>
        <translation>Commande %1 · profondeur &lt;b&gt;%2 mm&lt;/b&gt; · erreur de la pointe &lt;b&gt;%3 mm&lt;/b&gt; · %4 images/s</translation>
    </message>
    <message>
        <source>Resume</source>
        <translation>Reprendre</translation>
    </message>
    <message>
        <source>Cannot simulate this case: %1</source>
        <translation>Impossible de simuler ce cas : %1</translation>
    </message>
    <message>
        <source>Plan a path first (Plan step).</source>
        <translation>Planifiez d&apos;abord un trajet (étape Planifier).</translation>
    </message>
    <message>
        <source>Ready: press Start.</source>
        <translation>Prêt : appuyez sur Démarrer.</translation>
    </message>
    <message>
        <source>Paused: %1</source>
        <translation>En pause : %1</translation>
    </message>
    <message>
        <source>Inserting…</source>
        <translation>Insertion en cours…</translation>
    </message>
    <message>
        <source>Ended: &lt;b&gt;%1&lt;/b&gt;%2 after %3 commands; tip error mean %4 mm, max %5 mm.</source>
        <translation>Terminé : &lt;b&gt;%1&lt;/b&gt;%2 après %3 commandes ; erreur de la pointe moyenne %4 mm, max. %5 mm.</translation>
    </message>
    <message>
        <source>Failed: %1</source>
        <translation>Échec : %1</translation>
    </message>
    <message>
        <source>Real foam: register on the tracker&apos;s markers (no simulated foam)</source>
        <translation>Mousse réelle : recaler sur les marqueurs du localisateur (pas de mousse simulée)</translation>
    </message>
    <message>
        <source>The controller&apos;s model follows the foam the tracker sees (markers M0, M1, …) and the robot moves the real needle; without it the foam is simulated</source>
        <translation>Le modèle du contrôleur suit la mousse que voit le localisateur (marqueurs M0, M1, …) et le robot déplace l&apos;aiguille réelle ; sinon la mousse est simulée</translation>
    </message>
    <message>
        <source>A real foam needs a connected tracker and a robot that is inserting</source>
        <translation>Une mousse réelle demande un localisateur connecté et un robot en insertion</translation>
    </message>
    <message>
        <source>Register the foam</source>
        <translation>Recaler la mousse</translation>
    </message>
    <message>
        <source>Fit the markers the tracker sees now onto the model&apos;s (the foam at rest): needed before a real foam is guided</source>
        <translation>Ajuster les marqueurs que voit le localisateur sur ceux du modèle (mousse au repos) : nécessaire avant de guider une vraie mousse</translation>
    </message>
    <message>
        <source>Foam registration: none</source>
        <translation>Recalage de la mousse : aucun</translation>
    </message>
    <message>
        <source>Register the foam to the tracker first (Register the foam): the tracker&apos;s frame is not the model&apos;s</source>
        <translation>Recalez d&apos;abord la mousse sur le localisateur (Recaler la mousse) : le repère du localisateur n&apos;est pas celui du modèle</translation>
    </message>
    <message>
        <source>Foam registration: no planned case</source>
        <translation>Recalage de la mousse : aucun cas planifié</translation>
    </message>
    <message>
        <source>Foam registration: the tracker sees no fresh markers M0, M1, … (connect it first)</source>
        <translation>Recalage de la mousse : le localisateur ne voit aucun marqueur récent M0, M1, … (connectez-le d&apos;abord)</translation>
    </message>
    <message>
        <source>Foam registered on %1 markers: RMS %2 mm, largest %3 mm (M%4)</source>
        <translation>Mousse recalée sur %1 marqueurs : RMS %2 mm, plus grand %3 mm (M%4)</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::GuidePlots</name>
    <message>
        <source>Tip error</source>
        <translation>Erreur de la pointe</translation>
    </message>
    <message>
        <source>depth (mm)</source>
        <translation>profondeur (mm)</translation>
    </message>
    <message>
        <source>error (mm)</source>
        <translation>erreur (mm)</translation>
    </message>
    <message>
        <source>Controller rate</source>
        <translation>Cadence du contrôleur</translation>
    </message>
    <message>
        <source>time (s)</source>
        <translation>temps (s)</translation>
    </message>
    <message>
        <source>commands / s</source>
        <translation>commandes / s</translation>
    </message>
    <message>
        <source>Constraint forces</source>
        <translation>Forces des contraintes (λ)</translation>
    </message>
    <message>
        <source>force (N)</source>
        <translation>force (N)</translation>
    </message>
    <message>
        <source>tip error</source>
        <translation>erreur de la pointe</translation>
    </message>
    <message>
        <source>commands/s</source>
        <translation>commandes/s</translation>
    </message>
    <message>
        <source>controller |λ|</source>
        <translation>contrôleur |λ|</translation>
    </message>
    <message>
        <source>plant |λ|</source>
        <translation>système |λ|</translation>
    </message>
    <message>
        <source>tip contact</source>
        <translation>contact de la pointe</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::ImportPanel</name>
    <message>
        <source>Open the demo phantom</source>
        <translation>Ouvrir le fantôme de démonstration</translation>
    </message>
    <message>
        <source>Generate the synthetic CT of the paper&apos;s foam block, thread and markers</source>
        <translation>Générer le scanner synthétique du bloc de mousse, du fil et des marqueurs de l&apos;article</translation>
    </message>
    <message>
        <source>Open image file…</source>
        <translation>Ouvrir un fichier image…</translation>
    </message>
    <message>
        <source>NRRD, MetaImage, NIfTI or a single DICOM file</source>
        <translation>NRRD, MetaImage, NIfTI ou un fichier DICOM seul</translation>
    </message>
    <message>
        <source>Open DICOM folder…</source>
        <translation>Ouvrir un dossier DICOM…</translation>
    </message>
    <message>
        <source>List the DICOM series of a folder and choose one</source>
        <translation>Lister les séries DICOM d&apos;un dossier et en choisir une</translation>
    </message>
    <message>
        <source>Patient</source>
        <translation>Patient</translation>
    </message>
    <message>
        <source>Study</source>
        <translation>Étude</translation>
    </message>
    <message>
        <source>Series</source>
        <translation>Série</translation>
    </message>
    <message>
        <source>Description</source>
        <translation>Description</translation>
    </message>
    <message>
        <source>Slices</source>
        <translation>Coupes</translation>
    </message>
    <message>
        <source>DICOM series in the folder:</source>
        <translation>Séries DICOM du dossier :</translation>
    </message>
    <message>
        <source>Import the selected series</source>
        <translation>Importer la série sélectionnée</translation>
    </message>
    <message>
        <source>Select a series in the table first</source>
        <translation>Sélectionnez d&apos;abord une série dans le tableau</translation>
    </message>
    <message>
        <source>Import this series as the case&apos;s image</source>
        <translation>Importer cette série comme image du cas</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::MainWindow</name>
    <message>
        <source>the supports changed</source>
        <translation>les appuis ont changé</translation>
    </message>
    <message>
        <source>the trajectory changed</source>
        <translation>la trajectoire a changé</translation>
    </message>
    <message>
        <source>the mesh changed</source>
        <translation>le maillage a changé</translation>
    </message>
    <message>
        <source>&amp;About NeedleSteer</source>
        <translation>À &amp;propos de NeedleSteer</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Fichier</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Aide</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Quitter</translation>
    </message>
    <message>
        <source>&amp;Reset camera</source>
        <translation>&amp;Réinitialiser la caméra</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Affichage</translation>
    </message>
    <message>
        <source>About NeedleSteer</source>
        <translation>À propos de NeedleSteer</translation>
    </message>
    <message>
        <source>Ctrl+D</source>
        <translation>Ctrl+D</translation>
    </message>
    <message>
        <source>Main</source>
        <translation>Principale</translation>
    </message>
    <message>
        <source>NeedleSteer</source>
        <translation>NeedleSteer</translation>
    </message>
    <message>
        <source>Open &amp;demo case</source>
        <translation>Ouvrir le cas de &amp;démonstration</translation>
    </message>
    <message>
        <source>Show the whole scene</source>
        <translation>Afficher toute la scène</translation>
    </message>
    <message>
        <source>&lt;h3&gt;NeedleSteer %1&lt;/h3&gt;&lt;p&gt;Planning and guidance of robotic flexible-needle insertion into deformable structures, driven by an inverse finite-element simulation.&lt;/p&gt;&lt;p&gt;Licensed under the GNU General Public License, version 3 or later.&lt;/p&gt;&lt;p&gt;Built with:&lt;/p&gt;&lt;ul&gt;%2&lt;/ul&gt;</source>
        <translation>&lt;h3&gt;NeedleSteer %1&lt;/h3&gt;&lt;p&gt;Planification et guidage de l&apos;insertion robotisée d&apos;une aiguille flexible dans des structures déformables, pilotés par une simulation inverse par éléments finis.&lt;/p&gt;&lt;p&gt;Distribué sous la licence publique générale GNU, version 3 ou ultérieure.&lt;/p&gt;&lt;p&gt;Construit avec :&lt;/p&gt;&lt;ul&gt;%2&lt;/ul&gt;</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Annuler</translation>
    </message>
    <message>
        <source>Stop the running task (Esc)</source>
        <translation>Arrêter la tâche en cours (Échap)</translation>
    </message>
    <message>
        <source>%1: cancelled; nothing was changed.</source>
        <translation>%1 : annulé ; rien n’a été modifié.</translation>
    </message>
    <message>
        <source>The workflow: each step needs the one before</source>
        <translation>Le déroulement : chaque étape a besoin de la précédente</translation>
    </message>
    <message>
        <source>Axial</source>
        <translation>Axiale</translation>
    </message>
    <message>
        <source>Coronal</source>
        <translation>Coronale</translation>
    </message>
    <message>
        <source>Sagittal</source>
        <translation>Sagittale</translation>
    </message>
    <message>
        <source>3D</source>
        <translation>3D</translation>
    </message>
    <message>
        <source>Along the path</source>
        <translation>Le long du trajet</translation>
    </message>
    <message>
        <source>Needle&apos;s eye</source>
        <translation>Vue de l&apos;aiguille</translation>
    </message>
    <message>
        <source>Placement: click in a slice or on the foam in 3D to add a point; drag a point in a slice to move it.</source>
        <translation>Placement : cliquez dans une coupe ou sur la mousse en 3D pour ajouter un point ; faites glisser un point dans une coupe pour le déplacer.</translation>
    </message>
    <message>
        <source>Placement off: clicks move the cursor.</source>
        <translation>Placement désactivé : les clics déplacent le curseur.</translation>
    </message>
    <message>
        <source>Clear the trajectory</source>
        <translation>Effacer la trajectoire</translation>
    </message>
    <message>
        <source>Open the built-in demo: the phantom of the paper&apos;s foam block, imported, segmented, meshed and planned along its thread</source>
        <translation>Ouvrir la démonstration intégrée : le fantôme du bloc de mousse de l&apos;article, importé, segmenté, maillé et planifié le long de son fil</translation>
    </message>
    <message>
        <source>Open &amp;image…</source>
        <translation>Ouvrir une &amp;image…</translation>
    </message>
    <message>
        <source>Ctrl+I</source>
        <translation>Ctrl+I</translation>
    </message>
    <message>
        <source>Import a CT: NRRD, MetaImage, NIfTI or DICOM file</source>
        <translation>Importer un scanner : fichier NRRD, MetaImage, NIfTI ou DICOM</translation>
    </message>
    <message>
        <source>Open DICOM &amp;folder…</source>
        <translation>Ouvrir un &amp;dossier DICOM…</translation>
    </message>
    <message>
        <source>Ctrl+Shift+I</source>
        <translation>Ctrl+Shift+I</translation>
    </message>
    <message>
        <source>List the DICOM series of a folder</source>
        <translation>Lister les séries DICOM d&apos;un dossier</translation>
    </message>
    <message>
        <source>&amp;Open case…</source>
        <translation>&amp;Ouvrir un cas…</translation>
    </message>
    <message>
        <source>Open a saved plan (a .nscase folder)</source>
        <translation>Ouvrir un plan enregistré (un dossier .nscase)</translation>
    </message>
    <message>
        <source>&amp;Save case</source>
        <translation>&amp;Enregistrer le cas</translation>
    </message>
    <message>
        <source>Save the plan: labels, meshes, trajectory and parameters</source>
        <translation>Enregistrer le plan : étiquettes, maillages, trajectoire et paramètres</translation>
    </message>
    <message>
        <source>Save case &amp;as…</source>
        <translation>Enregistrer le cas &amp;sous…</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>&amp;Annuler</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>&amp;Rétablir</translation>
    </message>
    <message>
        <source>Open &amp;recent</source>
        <translation>Ouvrir un fichier &amp;récent</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Édition</translation>
    </message>
    <message>
        <source>&amp;Language</source>
        <translation>&amp;Langue</translation>
    </message>
    <message>
        <source>System</source>
        <translation>Système</translation>
    </message>
    <message>
        <source>Go to this step</source>
        <translation>Aller à cette étape</translation>
    </message>
    <message>
        <source>One click: the foam block, the thread&apos;s centerline, the markers and the obstacles (Ctrl+G)</source>
        <translation>En un clic : le bloc de mousse, la ligne centrale du fil, les marqueurs et les obstacles (Ctrl+G)</translation>
    </message>
    <message>
        <source>Needs the CT: this case&apos;s image was not found</source>
        <translation>Nécessite le scanner : l&apos;image de ce cas est introuvable</translation>
    </message>
    <message>
        <source>No thread was found in the segmentation</source>
        <translation>La segmentation n&apos;a trouvé aucun fil</translation>
    </message>
    <message>
        <source>Control points along the segmented thread&apos;s centerline, one every 10 mm (Ctrl+T)</source>
        <translation>Points de contrôle le long de la ligne centrale du fil segmenté, un tous les 10 mm (Ctrl+T)</translation>
    </message>
    <message>
        <source>untitled</source>
        <translation>sans titre</translation>
    </message>
    <message>
        <source>%1%2 — NeedleSteer</source>
        <translation>%1%2 — NeedleSteer</translation>
    </message>
    <message>
        <source>min dihedral (°)</source>
        <translation>dièdre min. (°)</translation>
    </message>
    <message>
        <source>Error: see the message above the panel.</source>
        <translation>Erreur : voir le message au-dessus du panneau.</translation>
    </message>
    <message>
        <source>Demo case: foam 120 × 60 × 10 mm, thread 80 mm, 25 markers, one obstacle; trajectory from the thread.</source>
        <translation>Cas de démonstration : mousse 120 × 60 × 10 mm, fil de 80 mm, 25 marqueurs, un obstacle ; trajectoire issue du fil.</translation>
    </message>
    <message>
        <source>Busy: wait for the running task or cancel it.</source>
        <translation>Occupé : attendez la fin de la tâche en cours ou annulez-la.</translation>
    </message>
    <message>
        <source>No thread was found in the segmentation: place the points by hand.</source>
        <translation>La segmentation n&apos;a trouvé aucun fil : placez les points à la main.</translation>
    </message>
    <message>
        <source>Trajectory from the thread</source>
        <translation>Trajectoire issue du fil</translation>
    </message>
    <message>
        <source>Open a CT image</source>
        <translation>Ouvrir une image de scanner</translation>
    </message>
    <message>
        <source>Images (*.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz *.dcm);;All files (*)</source>
        <translation>Images (*.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz *.dcm);;Tous les fichiers (*)</translation>
    </message>
    <message>
        <source>Open a DICOM folder</source>
        <translation>Ouvrir un dossier DICOM</translation>
    </message>
    <message>
        <source>Open a case: choose its case.json</source>
        <translation>Ouvrir un cas : choisissez son case.json</translation>
    </message>
    <message>
        <source>NeedleSteer case (case.json)</source>
        <translation>Cas NeedleSteer (case.json)</translation>
    </message>
    <message>
        <source>Save the case</source>
        <translation>Enregistrer le cas</translation>
    </message>
    <message>
        <source>NeedleSteer case folder (*.nscase)</source>
        <translation>Dossier de cas NeedleSteer (*.nscase)</translation>
    </message>
    <message>
        <source>The case was not saved: %1</source>
        <translation>Le cas n&apos;a pas été enregistré : %1</translation>
    </message>
    <message>
        <source>Saved %1.</source>
        <translation>%1 enregistré.</translation>
    </message>
    <message>
        <source>Busy: wait for the running task or cancel it, then open the case.</source>
        <translation>Occupé : attendez la fin de la tâche en cours ou annulez-la, puis ouvrez le cas.</translation>
    </message>
    <message>
        <source>The case was not opened: %1</source>
        <translation>Le cas n&apos;a pas été ouvert : %1</translation>
    </message>
    <message>
        <source>Restore the unsaved case?</source>
        <translation>Restaurer le cas non enregistré ?</translation>
    </message>
    <message>
        <source>NeedleSteer ended without saving the last case (%1). Restore it from the autosave?</source>
        <translation>NeedleSteer s&apos;est arrêté sans enregistrer le dernier cas (%1). Le restaurer depuis l&apos;enregistrement automatique ?</translation>
    </message>
    <message>
        <source>never saved</source>
        <translation>jamais enregistré</translation>
    </message>
    <message>
        <source>Restored from the autosave; save it to keep it.</source>
        <translation>Restauré depuis l&apos;enregistrement automatique ; enregistrez-le pour le conserver.</translation>
    </message>
    <message>
        <source>The language changes when NeedleSteer starts again.</source>
        <translation>La langue change au prochain démarrage de NeedleSteer.</translation>
    </message>
    <message>
        <source>Save the case?</source>
        <translation>Enregistrer le cas ?</translation>
    </message>
    <message>
        <source>The case has changes that are not saved.</source>
        <translation>Le cas comporte des modifications non enregistrées.</translation>
    </message>
    <message>
        <source>&amp;Emergency stop</source>
        <translation>&amp;Arrêt d&apos;urgence</translation>
    </message>
    <message>
        <source>Stop the robot and the insertion now</source>
        <translation>Arrêter immédiatement le robot et l&apos;insertion</translation>
    </message>
    <message>
        <source>Safety</source>
        <translation>Sécurité</translation>
    </message>
    <message>
        <source>EMERGENCY STOP</source>
        <translation>ARRÊT D&apos;URGENCE</translation>
    </message>
    <message>
        <source>Stop the robot and the insertion now (Esc)</source>
        <translation>Arrêter immédiatement le robot et l&apos;insertion (Échap)</translation>
    </message>
    <message>
        <source>Cameras (augmented reality)</source>
        <translation>Caméras (réalité augmentée)</translation>
    </message>
    <message>
        <source>Live plots</source>
        <translation>Courbes en direct</translation>
    </message>
    <message>
        <source>Inserting: Esc or EMERGENCY STOP stops everything.</source>
        <translation>Insertion en cours : Échap ou ARRÊT D&apos;URGENCE arrête tout.</translation>
    </message>
    <message>
        <source>The insertion ended (%1); recorded in %2</source>
        <translation>L&apos;insertion est terminée (%1) ; enregistrée dans %2</translation>
    </message>
    <message>
        <source>Robot fault: %1</source>
        <translation>Défaut du robot : %1</translation>
    </message>
    <message>
        <source>EMERGENCY STOP: the robot was told to stop and the insertion ended.</source>
        <translation>ARRÊT D&apos;URGENCE : l&apos;ordre d&apos;arrêt a été envoyé au robot et l&apos;insertion est terminée.</translation>
    </message>
    <message>
        <source>Hand–eye calibration applied: the next insertion sends its poses in the robot&apos;s frame.</source>
        <translation>Étalonnage main–œil appliqué : la prochaine insertion envoie ses poses dans le repère du robot.</translation>
    </message>
    <message>
        <source>Replay: a recorded camera frame cannot be decoded: %1</source>
        <translation>Relecture : une image de caméra enregistrée ne peut pas être décodée : %1</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::MeshPanel</name>
    <message>
        <source>Box: structured, the paper&apos;s mesh</source>
        <translation>Boîte : structuré, le maillage de l&apos;article</translation>
    </message>
    <message>
        <source>CGAL: from the labels</source>
        <translation>CGAL : à partir des étiquettes</translation>
    </message>
    <message>
        <source>The box mesher splits the foam&apos;s bounds into hexahedra of 6 tetrahedra; CGAL meshes the labelled tissue</source>
        <translation>Le mailleur boîte découpe l&apos;encombrement de la mousse en hexaèdres de 6 tétraèdres ; CGAL maille le tissu étiqueté</translation>
    </message>
    <message>
        <source>Mesher</source>
        <translation>Mailleur</translation>
    </message>
    <message>
        <source>The element count CGAL aims at</source>
        <translation>Le nombre d&apos;éléments visé par CGAL</translation>
    </message>
    <message>
        <source>Target elements</source>
        <translation>Éléments visés</translation>
    </message>
    <message>
        <source>Hexahedra along x, y and z (6 tetrahedra each); 24 × 6 × 3 gives the paper&apos;s 2592</source>
        <translation>Hexaèdres selon x, y et z (6 tétraèdres chacun) ; 24 × 6 × 3 donne les 2592 de l&apos;article</translation>
    </message>
    <message>
        <source>Box cells</source>
        <translation>Cellules de la boîte</translation>
    </message>
    <message>
        <source>Mesh the tissue</source>
        <translation>Mailler le tissu</translation>
    </message>
    <message>
        <source>Tetrahedra, the tissue&apos;s surface, and the hand-over to the simulation (Ctrl+M)</source>
        <translation>Tétraèdres, surface du tissu et transmission à la simulation (Ctrl+M)</translation>
    </message>
    <message>
        <source>Ctrl+M</source>
        <translation>Ctrl+M</translation>
    </message>
    <message>
        <source>Colour the 3D mesh by quality (smallest dihedral angle)</source>
        <translation>Colorer le maillage 3D selon la qualité (plus petit angle dièdre)</translation>
    </message>
    <message>
        <source>angles</source>
        <translation>angles</translation>
    </message>
    <message>
        <source>Dihedral angles (all 6 of every element)</source>
        <translation>Angles dièdres (les 6 de chaque élément)</translation>
    </message>
    <message>
        <source>degrees (bin start)</source>
        <translation>degrés (début de classe)</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1 tetrahedra&lt;/b&gt; on %2 nodes, %3 mm³&lt;br&gt;dihedral angles %4° … %5°&lt;br&gt;radius-edge ratio %6 … %7 (mean %8; regular: 0.61)</source>
        <translation>&lt;b&gt;%1 tétraèdres&lt;/b&gt; sur %2 nœuds, %3 mm³&lt;br&gt;angles dièdres %4° … %5°&lt;br&gt;rapport rayon/arête %6 … %7 (moyenne %8 ; régulier : 0,61)</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::PlanPanel</name>
    <message>
        <source>&lt;span style=&apos;color:#c00&apos;&gt;%1&lt;/span&gt;</source>
        <translation>&lt;span style=&apos;color:#c00&apos;&gt;%1&lt;/span&gt;</translation>
    </message>
    <message>
        <source>%1 nodes fixed, in orange in the 3D view.</source>
        <translation>%1 nœuds fixés, en orange dans la vue 3D.</translation>
    </message>
    <message>
        <source>1 node fixed, in orange in the 3D view.</source>
        <translation>1 nœud fixé, en orange dans la vue 3D.</translation>
    </message>
    <message>
        <source>as the case file gives them (%1)</source>
        <translation>comme le fichier du cas les donne (%1)</translation>
    </message>
    <message>
        <source>its thickness + face</source>
        <translation>sa face épaisseur +</translation>
    </message>
    <message>
        <source>its thickness − face (under it)</source>
        <translation>sa face épaisseur − (dessous)</translation>
    </message>
    <message>
        <source>its width + side face</source>
        <translation>sa face latérale largeur +</translation>
    </message>
    <message>
        <source>its width − side face</source>
        <translation>sa face latérale largeur −</translation>
    </message>
    <message>
        <source>its length + end face</source>
        <translation>sa face d&apos;extrémité longueur +</translation>
    </message>
    <message>
        <source>its length − end face</source>
        <translation>sa face d&apos;extrémité longueur −</translation>
    </message>
    <message>
        <source>its corner edges (the paper&apos;s clamping)</source>
        <translation>ses arêtes de coin (le bridage de l&apos;article)</translation>
    </message>
    <message>
        <source>Where the foam is fixed in the simulations: the edges or a face of its box, named in the foam&apos;s own axes (length the longest, thickness the shortest)</source>
        <translation>Où la mousse est fixée dans les simulations : les arêtes ou une face de sa boîte, nommées dans les axes de la mousse (la longueur la plus grande, l&apos;épaisseur la plus petite)</translation>
    </message>
    <message>
        <source>Held at</source>
        <translation>Tenue par</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#c00&apos;&gt;&lt;b&gt;Out of date:&lt;/b&gt; %1 since this dry run; run it again.&lt;/span&gt;&lt;br&gt;&lt;span style=&apos;color:#888&apos;&gt;%2&lt;/span&gt;</source>
        <translation>&lt;span style=&apos;color:#c00&apos;&gt;&lt;b&gt;Périmé :&lt;/b&gt; %1 depuis cet essai à blanc ; relancez-le.&lt;/span&gt;&lt;br&gt;&lt;span style=&apos;color:#888&apos;&gt;%2&lt;/span&gt;</translation>
    </message>
    <message>
        <source>Trajectory from the thread</source>
        <translation>Trajectoire issue du fil</translation>
    </message>
    <message>
        <source>Control points along the segmented thread&apos;s centerline, one every 10 mm (Ctrl+T)</source>
        <translation>Points de contrôle le long de la ligne centrale du fil segmenté, un tous les 10 mm (Ctrl+T)</translation>
    </message>
    <message>
        <source>Ctrl+T</source>
        <translation>Ctrl+T</translation>
    </message>
    <message>
        <source>Place points</source>
        <translation>Placer des points</translation>
    </message>
    <message>
        <source>Click in a slice view to add a point (near the path: inserted); drag points to move them (P)</source>
        <translation>Cliquez dans une vue en coupe pour ajouter un point (près du trajet : inséré) ; faites glisser les points pour les déplacer (P)</translation>
    </message>
    <message>
        <source>P</source>
        <translation>P</translation>
    </message>
    <message>
        <source>Delete point</source>
        <translation>Supprimer le point</translation>
    </message>
    <message>
        <source>Delete the selected control point (Del)</source>
        <translation>Supprimer le point de contrôle sélectionné (Suppr)</translation>
    </message>
    <message>
        <source>Clear</source>
        <translation>Effacer</translation>
    </message>
    <message>
        <source>Remove every control point (undoable)</source>
        <translation>Retirer tous les points de contrôle (annulable)</translation>
    </message>
    <message>
        <source>Point</source>
        <translation>Point</translation>
    </message>
    <message>
        <source>x (mm)</source>
        <translation>x (mm)</translation>
    </message>
    <message>
        <source>y (mm)</source>
        <translation>y (mm)</translation>
    </message>
    <message>
        <source>z (mm)</source>
        <translation>z (mm)</translation>
    </message>
    <message>
        <source>Along the path</source>
        <translation>Le long du trajet</translation>
    </message>
    <message>
        <source>The position the in-plane and needle&apos;s-eye views show</source>
        <translation>La position que montrent la vue dans le plan et la vue de l&apos;aiguille</translation>
    </message>
    <message>
        <source>%1 mm</source>
        <translation>%1 mm</translation>
    </message>
    <message>
        <source>Dry run</source>
        <translation>Essai à blanc</translation>
    </message>
    <message>
        <source>Simulate the closed-loop insertion of this plan (inverse controller and an independent plant) before any robot moves (Ctrl+R)</source>
        <translation>Simuler l&apos;insertion en boucle fermée de ce plan (contrôleur inverse et système indépendant) avant tout mouvement du robot (Ctrl+R)</translation>
    </message>
    <message>
        <source>Ctrl+R</source>
        <translation>Ctrl+R</translation>
    </message>
    <message>
        <source>entry</source>
        <translation>entrée</translation>
    </message>
    <message>
        <source>target</source>
        <translation>cible</translation>
    </message>
    <message>
        <source>No trajectory yet: take it from the thread, or place at least two points.</source>
        <translation>Pas encore de trajectoire : prenez-la du fil, ou placez au moins deux points.</translation>
    </message>
    <message>
        <source>Needs a trajectory of at least two points</source>
        <translation>Nécessite une trajectoire d&apos;au moins deux points</translation>
    </message>
    <message>
        <source>no obstacle</source>
        <translation>pas d&apos;obstacle</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#c00&apos;&gt;%1 mm: through obstacle %2&lt;/span&gt;</source>
        <translation>&lt;span style=&apos;color:#c00&apos;&gt;%1 mm : traverse l&apos;obstacle %2&lt;/span&gt;</translation>
    </message>
    <message>
        <source>%1 mm (obstacle %2, %3 mm along the path)</source>
        <translation>%1 mm (obstacle %2, à %3 mm le long du trajet)</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;span style=&apos;color:#c00&apos;&gt;%1 curve points lie outside the mesh&lt;/span&gt;</source>
        <translation>&lt;br&gt;&lt;span style=&apos;color:#c00&apos;&gt;%1 points de la courbe sont hors du maillage&lt;/span&gt;</translation>
    </message>
    <message>
        <source>Length &lt;b&gt;%1 mm&lt;/b&gt;; largest curvature &lt;b&gt;%2 1/mm&lt;/b&gt; (radius %3 mm); clearance %4%5</source>
        <translation>Longueur &lt;b&gt;%1 mm&lt;/b&gt; ; plus forte courbure &lt;b&gt;%2 1/mm&lt;/b&gt; (rayon %3 mm) ; marge %4%5</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::ReplayPanel</name>
    <message>
        <source>Open recording…</source>
        <translation>Ouvrir un enregistrement…</translation>
    </message>
    <message>
        <source>Open a recorded guidance session (*.nsrec)</source>
        <translation>Ouvrir une séance de guidage enregistrée (*.nsrec)</translation>
    </message>
    <message>
        <source>No recording open.</source>
        <translation>Aucun enregistrement ouvert.</translation>
    </message>
    <message>
        <source>Recording time (ms); drag to seek</source>
        <translation>Temps de l&apos;enregistrement (ms) ; faites glisser pour vous y déplacer</translation>
    </message>
    <message>
        <source>◀ Step</source>
        <translation>◀ Précédent</translation>
    </message>
    <message>
        <source>Back to the previous time at which something was recorded</source>
        <translation>Revenir à l&apos;instant précédent où quelque chose a été enregistré</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Lecture</translation>
    </message>
    <message>
        <source>Play or pause the recording (Space)</source>
        <translation>Lire ou mettre en pause l&apos;enregistrement (Espace)</translation>
    </message>
    <message>
        <source>Step ▶</source>
        <translation>Suivant ▶</translation>
    </message>
    <message>
        <source>On to the next time at which something was recorded</source>
        <translation>Passer à l&apos;instant suivant où quelque chose a été enregistré</translation>
    </message>
    <message>
        <source>%1×</source>
        <translation>%1×</translation>
    </message>
    <message>
        <source>Playback speed</source>
        <translation>Vitesse de lecture</translation>
    </message>
    <message>
        <source>re-simulated</source>
        <translation>resimulé</translation>
    </message>
    <message>
        <source>now</source>
        <translation>maintenant</translation>
    </message>
    <message>
        <source>recorded</source>
        <translation>enregistré</translation>
    </message>
    <message>
        <source>Tip error against depth</source>
        <translation>Erreur de la pointe en fonction de la profondeur</translation>
    </message>
    <message>
        <source>depth (mm)</source>
        <translation>profondeur (mm)</translation>
    </message>
    <message>
        <source>error (mm)</source>
        <translation>erreur (mm)</translation>
    </message>
    <message>
        <source>Export CSV…</source>
        <translation>Exporter en CSV…</translation>
    </message>
    <message>
        <source>One CSV file per table (lengths in mm, angles in rad, time in s) into a folder</source>
        <translation>Un fichier CSV par table (longueurs en mm, angles en rad, temps en s) dans un dossier</translation>
    </message>
    <message>
        <source>Re-simulate with other controller parameters</source>
        <translation>Resimuler avec d&apos;autres paramètres du contrôleur</translation>
    </message>
    <message>
        <source> Pa</source>
        <translation> Pa</translation>
    </message>
    <message>
        <source>The controller&apos;s tissue Young&apos;s modulus E</source>
        <translation>Le module de Young E du tissu dans le contrôleur</translation>
    </message>
    <message>
        <source>The controller&apos;s axial resistance μ_n, in [0, 1]</source>
        <translation>La résistance axiale μ_n du contrôleur, dans [0, 1]</translation>
    </message>
    <message>
        <source> mm</source>
        <translation> mm</translation>
    </message>
    <message>
        <source>The controller&apos;s spacing d_n of the sliding constraints</source>
        <translation>L&apos;espacement d_n des contraintes de glissement du contrôleur</translation>
    </message>
    <message>
        <source>η of eq. 21, in [0, 1]</source>
        <translation>η de l&apos;éq. 21, dans [0, 1]</translation>
    </message>
    <message>
        <source> mm/s</source>
        <translation> mm/s</translation>
    </message>
    <message>
        <source>The robot&apos;s velocity limit</source>
        <translation>La vitesse limite du robot</translation>
    </message>
    <message>
        <source>Upper limit on the commands of the re-simulation</source>
        <translation>Nombre maximal de commandes de la resimulation</translation>
    </message>
    <message>
        <source>Tissue E</source>
        <translation>E du tissu</translation>
    </message>
    <message>
        <source>μ_n</source>
        <translation>μ_n</translation>
    </message>
    <message>
        <source>d_n</source>
        <translation>d_n</translation>
    </message>
    <message>
        <source>η</source>
        <translation>η</translation>
    </message>
    <message>
        <source>Max speed</source>
        <translation>Vitesse max.</translation>
    </message>
    <message>
        <source>Max commands</source>
        <translation>Commandes max.</translation>
    </message>
    <message>
        <source>Re-simulate…</source>
        <translation>Resimuler…</translation>
    </message>
    <message>
        <source>Run the recorded scenario again in the background: the controller with these parameters, the plant as recorded</source>
        <translation>Rejouer le scénario enregistré en arrière-plan : le contrôleur avec ces paramètres, le système tel qu&apos;enregistré</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>Annuler</translation>
    </message>
    <message>
        <source>Re-simulation failed: %1</source>
        <translation>La resimulation a échoué : %1</translation>
    </message>
    <message>
        <source>Open recording</source>
        <translation>Ouvrir un enregistrement</translation>
    </message>
    <message>
        <source>NeedleSteer recordings (*.nsrec);;All files (*)</source>
        <translation>Enregistrements NeedleSteer (*.nsrec);;Tous les fichiers (*)</translation>
    </message>
    <message>
        <source>Cannot open the recording: %1</source>
        <translation>Impossible d&apos;ouvrir l&apos;enregistrement : %1</translation>
    </message>
    <message>
        <source>Cannot read the recording: %1</source>
        <translation>Impossible de lire l&apos;enregistrement : %1</translation>
    </message>
    <message>
        <source>%1 mm</source>
        <translation>%1 mm</translation>
    </message>
    <message>
        <source>none</source>
        <translation>aucune</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;, started %2</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;, démarré le %2</translation>
    </message>
    <message>
        <source>Duration &lt;b&gt;%1 s&lt;/b&gt;; &lt;b&gt;%2&lt;/b&gt; commands, &lt;b&gt;%3&lt;/b&gt; frames, %4 controller states, %5 simulation states</source>
        <translation>Durée &lt;b&gt;%1 s&lt;/b&gt; ; &lt;b&gt;%2&lt;/b&gt; commandes, &lt;b&gt;%3&lt;/b&gt; images, %4 états du contrôleur, %5 états de la simulation</translation>
    </message>
    <message>
        <source>Final tip error &lt;b&gt;%1&lt;/b&gt; at depth %2; status &lt;b&gt;%3&lt;/b&gt;; %4 samples dropped</source>
        <translation>Erreur finale de la pointe &lt;b&gt;%1&lt;/b&gt; à la profondeur %2 ; statut &lt;b&gt;%3&lt;/b&gt; ; %4 échantillons perdus</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#a60&apos;&gt;No scenario to re-simulate: %1&lt;/span&gt;</source>
        <translation>&lt;span style=&apos;color:#a60&apos;&gt;Aucun scénario à resimuler : %1&lt;/span&gt;</translation>
    </message>
    <message>
        <source>%1 s / %2 s</source>
        <translation>%1 s / %2 s</translation>
    </message>
    <message>
        <source>Command %1: tip error &lt;b&gt;%2 mm&lt;/b&gt;, depth &lt;b&gt;%3 mm&lt;/b&gt;, %4</source>
        <translation>Commande %1 : erreur de la pointe &lt;b&gt;%2 mm&lt;/b&gt;, profondeur &lt;b&gt;%3 mm&lt;/b&gt;, %4</translation>
    </message>
    <message>
        <source>No controller state yet.</source>
        <translation>Pas encore d&apos;état du contrôleur.</translation>
    </message>
    <message>
        <source>&lt;span style=&apos;color:#a60&apos;&gt;The simulation state has %1 tissue nodes, the scenario&apos;s plant mesh %2: not shown&lt;/span&gt;</source>
        <translation>&lt;span style=&apos;color:#a60&apos;&gt;L&apos;état de la simulation a %1 nœuds de tissu, le maillage du système du scénario %2 : non affiché&lt;/span&gt;</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>The recording holds no scenario that can be simulated: %1</source>
        <translation>L&apos;enregistrement ne contient aucun scénario simulable : %1</translation>
    </message>
    <message>
        <source>Cannot seek: %1</source>
        <translation>Impossible de se déplacer dans l&apos;enregistrement : %1</translation>
    </message>
    <message>
        <source>Cannot step: %1</source>
        <translation>Pas à pas impossible : %1</translation>
    </message>
    <message>
        <source>Export the recording as CSV into</source>
        <translation>Exporter l&apos;enregistrement en CSV dans</translation>
    </message>
    <message>
        <source>CSV export failed: %1</source>
        <translation>L&apos;export CSV a échoué : %1</translation>
    </message>
    <message>
        <source>%1 CSV files written to %2: %3</source>
        <translation>%1 fichiers CSV écrits dans %2 : %3</translation>
    </message>
    <message>
        <source>Cannot re-simulate: %1</source>
        <translation>Impossible de resimuler : %1</translation>
    </message>
    <message>
        <source>no recording open</source>
        <translation>aucun enregistrement ouvert</translation>
    </message>
    <message>
        <source>Cannot re-simulate: a re-simulation is already running</source>
        <translation>Impossible de resimuler : une resimulation est déjà en cours</translation>
    </message>
    <message>
        <source>Re-simulating…</source>
        <translation>Resimulation…</translation>
    </message>
    <message>
        <source>Re-simulation</source>
        <translation>Resimulation</translation>
    </message>
    <message>
        <source>final tip error (mm)</source>
        <translation>erreur finale de la pointe (mm)</translation>
    </message>
    <message>
        <source>mean tip error, needle in (mm)</source>
        <translation>erreur moyenne de la pointe, aiguille insérée (mm)</translation>
    </message>
    <message>
        <source>commands</source>
        <translation>commandes</translation>
    </message>
    <message>
        <source>status</source>
        <translation>statut</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::ResliceView</name>
    <message>
        <source>In-plane</source>
        <translation>Dans le plan</translation>
    </message>
    <message>
        <source>Needle&apos;s eye</source>
        <translation>Vue de l&apos;aiguille</translation>
    </message>
    <message>
        <source>%1: no trajectory</source>
        <translation>%1 : pas de trajectoire</translation>
    </message>
    <message>
        <source>%1  %2 / %3 mm</source>
        <translation>%1  %2 / %3 mm</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::RobotPanel</name>
    <message>
        <source>Disconnected</source>
        <translation>Déconnecté</translation>
    </message>
    <message>
        <source>Connected</source>
        <translation>Connecté</translation>
    </message>
    <message>
        <source>Ready</source>
        <translation>Prêt</translation>
    </message>
    <message>
        <source>Inserting</source>
        <translation>En insertion</translation>
    </message>
    <message>
        <source>Paused</source>
        <translation>En pause</translation>
    </message>
    <message>
        <source>Stopped</source>
        <translation>Arrêté</translation>
    </message>
    <message>
        <source>FAULT</source>
        <translation>EN DÉFAUT</translation>
    </message>
    <message>
        <source>Connect</source>
        <translation>Connecter</translation>
    </message>
    <message>
        <source>Disconnect</source>
        <translation>Déconnecter</translation>
    </message>
    <message>
        <source>Initialize</source>
        <translation>Initialiser</translation>
    </message>
    <message>
        <source>Start insertion</source>
        <translation>Démarrer l&apos;insertion</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>Resume</source>
        <translation>Reprendre</translation>
    </message>
    <message>
        <source>Stop</source>
        <translation>Arrêter</translation>
    </message>
    <message>
        <source>EMERGENCY STOP</source>
        <translation>ARRÊT D&apos;URGENCE</translation>
    </message>
    <message>
        <source>Reset fault</source>
        <translation>Acquitter le défaut</translation>
    </message>
    <message>
        <source>Robot connection (OpenIGTLink)</source>
        <translation>Connexion au robot (OpenIGTLink)</translation>
    </message>
    <message>
        <source>Host name or IP address of the robot&apos;s OpenIGTLink server</source>
        <translation>Nom d&apos;hôte ou adresse IP du serveur OpenIGTLink du robot</translation>
    </message>
    <message>
        <source>Host</source>
        <translation>Hôte</translation>
    </message>
    <message>
        <source>TCP port of the robot&apos;s OpenIGTLink server (usually 18944)</source>
        <translation>Port TCP du serveur OpenIGTLink du robot (habituellement 18944)</translation>
    </message>
    <message>
        <source>Port</source>
        <translation>Port</translation>
    </message>
    <message>
        <source>Device name of the target poses sent to the robot (TRANSFORM, 1 to 20 characters)</source>
        <translation>Nom de périphérique des poses cibles envoyées au robot (TRANSFORM, 1 à 20 caractères)</translation>
    </message>
    <message>
        <source>Target device</source>
        <translation>Périphérique cible</translation>
    </message>
    <message>
        <source>Device name of the robot&apos;s current pose (TRANSFORM, 1 to 20 characters)</source>
        <translation>Nom de périphérique de la pose actuelle du robot (TRANSFORM, 1 à 20 caractères)</translation>
    </message>
    <message>
        <source>Pose device</source>
        <translation>Périphérique de pose</translation>
    </message>
    <message>
        <source>Device name of the robot&apos;s STATUS messages (1 to 20 characters)</source>
        <translation>Nom de périphérique des messages STATUS du robot (1 à 20 caractères)</translation>
    </message>
    <message>
        <source>Status device</source>
        <translation>Périphérique d&apos;état</translation>
    </message>
    <message>
        <source> mm/s</source>
        <translation> mm/s</translation>
    </message>
    <message>
        <source>No target is sent that would move the robot faster than this</source>
        <translation>Les cibles envoyées ne déplacent jamais le robot plus vite que cette limite</translation>
    </message>
    <message>
        <source>Speed limit</source>
        <translation>Vitesse limite</translation>
    </message>
    <message>
        <source>The box in the robot&apos;s frame that every target must lie in; a target outside it is refused</source>
        <translation>La boîte, dans le repère du robot, où toute cible doit se trouver ; une cible hors de cette boîte est refusée</translation>
    </message>
    <message>
        <source>Workspace min</source>
        <translation>Espace de travail min.</translation>
    </message>
    <message>
        <source>Workspace max</source>
        <translation>Espace de travail max.</translation>
    </message>
    <message>
        <source> ms</source>
        <translation> ms</translation>
    </message>
    <message>
        <source>A robot that may move and sends no pose for this long is stopped and the link faults</source>
        <translation>Un robot autorisé à bouger qui n&apos;envoie aucune pose pendant cette durée est arrêté et la liaison passe en défaut</translation>
    </message>
    <message>
        <source>Watchdog</source>
        <translation>Chien de garde</translation>
    </message>
    <message>
        <source>Robot</source>
        <translation>Robot</translation>
    </message>
    <message>
        <source>Stop the robot at once (CMD EMERGENCY), in every connected state</source>
        <translation>Arrêter immédiatement le robot (CMD EMERGENCY), dans tout état connecté</translation>
    </message>
    <message>
        <source>Robot events, newest last (the last %1 lines)</source>
        <translation>Événements du robot, le plus récent en dernier (les %1 dernières lignes)</translation>
    </message>
    <message>
        <source>Tracker</source>
        <translation>Localisateur</translation>
    </message>
    <message>
        <source>Marker</source>
        <translation>Marqueur</translation>
    </message>
    <message>
        <source>Residual (mm)</source>
        <translation>Résidu (mm)</translation>
    </message>
    <message>
        <source>Tracker: none</source>
        <translation>Localisateur : aucun</translation>
    </message>
    <message>
        <source>Pose: none received</source>
        <translation>Pose : aucune reçue</translation>
    </message>
    <message>
        <source>Last STATUS: none received</source>
        <translation>Dernier STATUS : aucun reçu</translation>
    </message>
    <message>
        <source>Targets sent: 0 (clamped to the speed limit: 0)</source>
        <translation>Cibles envoyées : 0 (bornées à la vitesse limite : 0)</translation>
    </message>
    <message>
        <source>The robot link cannot be replaced during an insertion</source>
        <translation>La liaison avec le robot ne peut pas être remplacée pendant une insertion</translation>
    </message>
    <message>
        <source>No robot link: connect to a robot first</source>
        <translation>Pas de liaison avec un robot : connectez-vous d&apos;abord à un robot</translation>
    </message>
    <message>
        <source>Host: enter the robot&apos;s host name or IP address (e.g. 127.0.0.1)</source>
        <translation>Hôte : saisissez le nom d&apos;hôte ou l&apos;adresse IP du robot (p. ex. 127.0.0.1)</translation>
    </message>
    <message>
        <source>Host: &apos;%1&apos; is not a host name or IP address (it contains a space)</source>
        <translation>Hôte : « %1 » n&apos;est ni un nom d&apos;hôte ni une adresse IP (il contient un espace)</translation>
    </message>
    <message>
        <source>%1: enter a device name (1 to 20 characters)</source>
        <translation>%1 : saisissez un nom de périphérique (1 à 20 caractères)</translation>
    </message>
    <message>
        <source>%1: &apos;%2&apos; has %3 characters; OpenIGTLink device names have at most 20</source>
        <translation>%1 : « %2 » compte %3 caractères ; les noms de périphérique OpenIGTLink en ont au plus 20</translation>
    </message>
    <message>
        <source>%1: &apos;%2&apos; may contain only printable ASCII characters without spaces</source>
        <translation>%1 : « %2 » ne peut contenir que des caractères ASCII imprimables, sans espace</translation>
    </message>
    <message>
        <source>Workspace: the %1 minimum (%2 mm) must be less than its maximum (%3 mm)</source>
        <translation>Espace de travail : le minimum en %1 (%2 mm) doit être inférieur au maximum (%3 mm)</translation>
    </message>
    <message>
        <source>The application set the robot link: these settings do not apply to it</source>
        <translation>La liaison avec le robot a été définie par l&apos;application : ces réglages ne s&apos;y appliquent pas</translation>
    </message>
    <message>
        <source>Disconnect to change the settings</source>
        <translation>Déconnectez pour modifier les réglages</translation>
    </message>
    <message>
        <source>Not available while the robot is %1</source>
        <translation>Indisponible tant que le robot est %1</translation>
    </message>
    <message>
        <source>Connecting …</source>
        <translation>Connexion en cours…</translation>
    </message>
    <message>
        <source>Robot: %1</source>
        <translation>Robot : %1</translation>
    </message>
    <message>
        <source>Connect refused: the robot is %1</source>
        <translation>Connexion refusée : le robot est %1</translation>
    </message>
    <message>
        <source>Connect refused: %1</source>
        <translation>Connexion refusée : %1</translation>
    </message>
    <message>
        <source>Connect refused: an insertion is using the robot link</source>
        <translation>Connexion refusée : une insertion utilise la liaison avec le robot</translation>
    </message>
    <message>
        <source>Cannot create the robot link: %1</source>
        <translation>Impossible de créer la liaison avec le robot : %1</translation>
    </message>
    <message>
        <source>Connecting to %1:%2 …</source>
        <translation>Connexion à %1:%2 …</translation>
    </message>
    <message>
        <source>%1: no robot link</source>
        <translation>« %1 » : pas de liaison avec le robot</translation>
    </message>
    <message>
        <source>%1 refused: %2</source>
        <translation>« %1 » refusé : %2</translation>
    </message>
    <message>
        <source>%1 requested</source>
        <translation>« %1 » demandé</translation>
    </message>
    <message>
        <source>Emergency stop: no robot link, nothing to stop</source>
        <translation>Arrêt d&apos;urgence : pas de liaison avec le robot, rien à arrêter</translation>
    </message>
    <message>
        <source>EMERGENCY STOP refused: %1</source>
        <translation>ARRÊT D&apos;URGENCE refusé : %1</translation>
    </message>
    <message>
        <source>EMERGENCY STOP requested</source>
        <translation>ARRÊT D&apos;URGENCE demandé</translation>
    </message>
    <message>
        <source>EMERGENCY STOP while %1: %2</source>
        <translation>ARRÊT D&apos;URGENCE alors que le robot est %1 : %2</translation>
    </message>
    <message>
        <source>requested</source>
        <translation>demandé</translation>
    </message>
    <message>
        <source>refused: %1</source>
        <translation>refusé : %1</translation>
    </message>
    <message>
        <source>Stop requested instead</source>
        <translation>Arrêt demandé à la place</translation>
    </message>
    <message>
        <source>Stop refused too: %1</source>
        <translation>Arrêt refusé lui aussi : %1</translation>
    </message>
    <message>
        <source>Emergency stop: the robot is %1, nothing to stop</source>
        <translation>Arrêt d&apos;urgence : le robot est %1, rien à arrêter</translation>
    </message>
    <message>
        <source>no rotation</source>
        <translation>sans rotation</translation>
    </message>
    <message>
        <source>rotated %1° about (%2, %3, %4)</source>
        <translation>tourné de %1° autour de (%2, %3, %4)</translation>
    </message>
    <message>
        <source>Pose: x %1, y %2, z %3 mm; %4</source>
        <translation>Pose : x %1, y %2, z %3 mm ; %4</translation>
    </message>
    <message>
        <source> (detected %1 ms after the last pose)</source>
        <translation> (détecté %1 ms après la dernière pose)</translation>
    </message>
    <message>
        <source>FAULT: %1%2</source>
        <translation>DÉFAUT : %1%2</translation>
    </message>
    <message>
        <source>Robot %1%2</source>
        <translation>Robot %1%2</translation>
    </message>
    <message>
        <source> (last received before the fault)</source>
        <translation> (dernière reçue avant le défaut)</translation>
    </message>
    <message>
        <source>Last STATUS: %1 (code %2%3)</source>
        <translation>Dernier STATUS : %1 (code %2%3)</translation>
    </message>
    <message>
        <source>no name</source>
        <translation>sans nom</translation>
    </message>
    <message>
        <source>Acknowledged: %1</source>
        <translation>Accusé de réception : %1</translation>
    </message>
    <message>
        <source>Message rejected: %1</source>
        <translation>Message rejeté : %1</translation>
    </message>
    <message>
        <source>Targets sent: %1 (clamped to the speed limit: %2)</source>
        <translation>Cibles envoyées : %1 (bornées à la vitesse limite : %2)</translation>
    </message>
    <message>
        <source>newest %1 ms old</source>
        <translation>la plus récente date de %1 ms</translation>
    </message>
    <message>
        <source>no data yet</source>
        <translation>pas encore de données</translation>
    </message>
    <message>
        <source>Tracker: %1; %2, %3; %4 messages, %5 rejected</source>
        <translation>Localisateur : %1 ; %2, %3 ; %4 messages, %5 rejetés</translation>
    </message>
    <message>
        <source>connected</source>
        <translation>connecté</translation>
    </message>
    <message>
        <source>not connected</source>
        <translation>non connecté</translation>
    </message>
    <message>
        <source>STALE</source>
        <translation>PÉRIMÉ</translation>
    </message>
    <message>
        <source>fresh</source>
        <translation>à jour</translation>
    </message>
    <message>
        <source>; last error: %1</source>
        <translation> ; dernière erreur : %1</translation>
    </message>
    <message>
        <source>Marker %1</source>
        <translation>Marqueur %1</translation>
    </message>
    <message>
        <source>Hand–eye calibration: none</source>
        <translation>Étalonnage main–œil : aucun</translation>
    </message>
    <message>
        <source>Hand–eye calibration: RMS %1 mm, largest %2 mm (%3)</source>
        <translation>Étalonnage main–œil : RMS %1 mm, max. %2 mm (%3)</translation>
    </message>
    <message>
        <source>Use the simulated robot</source>
        <translation>Utiliser le robot simulé</translation>
    </message>
    <message>
        <source>No robot here: the bundled simulated robot (OpenIGTLink on 127.0.0.1), coupled to a simulation of the paper&apos;s foam, at the needle&apos;s start pose</source>
        <translation>Pas de robot ici : le robot simulé fourni (OpenIGTLink sur 127.0.0.1), couplé à une simulation de la mousse de l&apos;article, à la pose de départ de l&apos;aiguille</translation>
    </message>
    <message>
        <source>The simulated robot can replace a disconnected link only (the robot is %1)</source>
        <translation>Le robot simulé ne peut remplacer qu&apos;une liaison déconnectée (le robot est %1)</translation>
    </message>
    <message>
        <source>Simulated robot refused: %1</source>
        <translation>Robot simulé refusé : %1</translation>
    </message>
    <message>
        <source>Cannot start the simulated robot: %1</source>
        <translation>Impossible de démarrer le robot simulé : %1</translation>
    </message>
    <message>
        <source>Simulated robot on 127.0.0.1, in the case&apos;s foam: connect, initialise and start it as a real one</source>
        <translation>Robot simulé sur 127.0.0.1, dans la mousse du cas : connectez-le, initialisez-le et démarrez-le comme un vrai robot</translation>
    </message>
    <message>
        <source>Simulated robot on 127.0.0.1, in the paper&apos;s foam (no case): connect, initialise and start it as a real one</source>
        <translation>Robot simulé sur 127.0.0.1, dans la mousse de l&apos;article (aucun cas) : connectez-le, initialisez-le et démarrez-le comme un vrai robot</translation>
    </message>
    <message>
        <source>port </source>
        <translation>port </translation>
    </message>
    <message>
        <source>The tracker&apos;s OpenIGTLink server, on the robot&apos;s host (POINT, TRANSFORM or TDATA)</source>
        <translation>Le serveur OpenIGTLink du localisateur, sur l&apos;hôte du robot (POINT, TRANSFORM ou TDATA)</translation>
    </message>
    <message>
        <source>Connect tracker</source>
        <translation>Connecter le localisateur</translation>
    </message>
    <message>
        <source>Stale tracking data pauses the insertion while it lasts</source>
        <translation>Des données de localisation périmées mettent l&apos;insertion en pause tant qu&apos;elles durent</translation>
    </message>
    <message>
        <source>Cannot start the tracker link: %1</source>
        <translation>Impossible de démarrer la liaison avec le localisateur : %1</translation>
    </message>
    <message>
        <source>Tracker: connecting to %1:%2</source>
        <translation>Localisateur : connexion à %1:%2</translation>
    </message>
    <message>
        <source>Reconnect tracker</source>
        <translation>Reconnecter le localisateur</translation>
    </message>
    <message>
        <source>holder markers: x,y,z; x,y,z; … (mm, end-effector frame)</source>
        <translation>marqueurs du porte-aiguille : x,y,z; x,y,z; … (mm, repère de l&apos;effecteur)</translation>
    </message>
    <message>
        <source>The needle holder&apos;s markers in the end-effector frame (mm), in the order the tracker names them HolderMarker1, HolderMarker2, …</source>
        <translation>Les marqueurs du porte-aiguille dans le repère de l&apos;effecteur (mm), dans l&apos;ordre où le localisateur les nomme HolderMarker1, HolderMarker2, …</translation>
    </message>
    <message>
        <source>Add pose</source>
        <translation>Ajouter la pose</translation>
    </message>
    <message>
        <source>Record the robot&apos;s pose and the holder markers the tracker sees now</source>
        <translation>Enregistrer la pose du robot et les marqueurs du porte-aiguille que le localisateur voit maintenant</translation>
    </message>
    <message>
        <source>Calibrate</source>
        <translation>Étalonner</translation>
    </message>
    <message>
        <source>Robot to tracker transform by Umeyama&apos;s method, with each marker&apos;s residual</source>
        <translation>Transformation du robot vers le localisateur par la méthode d&apos;Umeyama, avec le résidu de chaque marqueur</translation>
    </message>
    <message>
        <source>Holder markers: &apos;%1&apos; is not x,y,z in mm</source>
        <translation>Marqueurs du porte-aiguille : « %1 » n&apos;est pas x,y,z en mm</translation>
    </message>
    <message>
        <source>Holder markers: give at least 3 (x,y,z in mm, separated by &apos;;&apos;)</source>
        <translation>Marqueurs du porte-aiguille : en donner au moins 3 (x,y,z en mm, séparés par « ; »)</translation>
    </message>
    <message>
        <source>Add pose: the robot sends no pose (connect it first)</source>
        <translation>Ajouter la pose : le robot n&apos;envoie aucune pose (le connecter d&apos;abord)</translation>
    </message>
    <message>
        <source>Add pose: the tracker&apos;s data are missing or stale</source>
        <translation>Ajouter la pose : les données du localisateur manquent ou sont périmées</translation>
    </message>
    <message>
        <source>Add pose: the tracker does not see %1</source>
        <translation>Ajouter la pose : le localisateur ne voit pas %1</translation>
    </message>
    <message>
        <source>%1, pose %2</source>
        <translation>%1, pose %2</translation>
    </message>
    <message>
        <source>Calibration pose %1 added (%2 markers)</source>
        <translation>Pose d&apos;étalonnage %1 ajoutée (%2 marqueurs)</translation>
    </message>
    <message>
        <source>Hand–eye calibration failed: %1</source>
        <translation>Échec de l&apos;étalonnage main–œil : %1</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::SceneView</name>
    <message>
        <source>min dihedral (°)</source>
        <translation>dièdre min. (°)</translation>
    </message>
    <message>
        <source>von Mises (kPa)</source>
        <translation>von Mises (kPa)</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::SegmentPanel</name>
    <message>
        <source>&lt;b&gt;Thresholds&lt;/b&gt; (HU) — the overlay previews them</source>
        <translation>&lt;b&gt;Seuils&lt;/b&gt; (UH) — la superposition les prévisualise</translation>
    </message>
    <message>
        <source>Air / foam</source>
        <translation>Air / mousse</translation>
    </message>
    <message>
        <source>Voxels above this are foam (air −1000, soft foams −950…−800)</source>
        <translation>Les voxels au-dessus sont de la mousse (air −1000, mousses souples −950…−800)</translation>
    </message>
    <message>
        <source>Obstacle from</source>
        <translation>Obstacle à partir de</translation>
    </message>
    <message>
        <source>Voxels between this and the bright threshold, inside the foam, are obstacles</source>
        <translation>Les voxels entre cette valeur et le seuil brillant, dans la mousse, sont des obstacles</translation>
    </message>
    <message>
        <source>Bright (thread, markers)</source>
        <translation>Brillant (fil, marqueurs)</translation>
    </message>
    <message>
        <source>Voxels above this are metal or ceramic: the thread and the markers</source>
        <translation>Les voxels au-dessus sont du métal ou de la céramique : le fil et les marqueurs</translation>
    </message>
    <message>
        <source>Overlay opacity (%)</source>
        <translation>Opacité de la superposition (%)</translation>
    </message>
    <message>
        <source>How strongly the labels cover the CT in the slice views</source>
        <translation>À quel point les étiquettes couvrent le scanner dans les vues en coupe</translation>
    </message>
    <message>
        <source>Segment foam, thread and markers</source>
        <translation>Segmenter la mousse, le fil et les marqueurs</translation>
    </message>
    <message>
        <source>One click: the foam block, the thread&apos;s centerline, the markers and the obstacles (Ctrl+G)</source>
        <translation>En un clic : le bloc de mousse, la ligne centrale du fil, les marqueurs et les obstacles (Ctrl+G)</translation>
    </message>
    <message>
        <source>Ctrl+G</source>
        <translation>Ctrl+G</translation>
    </message>
    <message>
        <source>Result</source>
        <translation>Résultat</translation>
    </message>
    <message>
        <source>Value</source>
        <translation>Valeur</translation>
    </message>
    <message>
        <source>Foam</source>
        <translation>Mousse</translation>
    </message>
    <message>
        <source>%1 mm³</source>
        <translation>%1 mm³</translation>
    </message>
    <message>
        <source>Size</source>
        <translation>Taille</translation>
    </message>
    <message>
        <source>%1 × %2 × %3 mm</source>
        <translation>%1 × %2 × %3 mm</translation>
    </message>
    <message>
        <source>Mean density</source>
        <translation>Densité moyenne</translation>
    </message>
    <message>
        <source>%1 HU</source>
        <translation>%1 UH</translation>
    </message>
    <message>
        <source>Thread</source>
        <translation>Fil</translation>
    </message>
    <message>
        <source>not found</source>
        <translation>introuvable</translation>
    </message>
    <message>
        <source>%1 mm</source>
        <translation>%1 mm</translation>
    </message>
    <message>
        <source>Centerline points</source>
        <translation>Points de la ligne centrale</translation>
    </message>
    <message>
        <source>Markers</source>
        <translation>Marqueurs</translation>
    </message>
    <message>
        <source>Mean volume</source>
        <translation>Volume moyen</translation>
    </message>
    <message>
        <source>Obstacles</source>
        <translation>Obstacles</translation>
    </message>
    <message>
        <source>Obstacle %1</source>
        <translation>Obstacle %1</translation>
    </message>
    <message>
        <source>r %1 mm at (%2, %3) mm</source>
        <translation>r %1 mm en (%2, %3) mm</translation>
    </message>
    <message>
        <source>Warning</source>
        <translation>Avertissement</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::SliceView</name>
    <message>
        <source>Axial</source>
        <translation>Axiale</translation>
    </message>
    <message>
        <source>Coronal</source>
        <translation>Coronale</translation>
    </message>
    <message>
        <source>Sagittal</source>
        <translation>Sagittale</translation>
    </message>
    <message>
        <source>%1: no image</source>
        <translation>%1 : pas d’image</translation>
    </message>
    <message>
        <source>%1  %2/%3  %4 = %5 mm  W %6 L %7</source>
        <translation>%1  %2/%3  %4 = %5 mm  F %6 N %7</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::TrajectoryCommand</name>
    <message>
        <source>Add point</source>
        <translation>Ajouter un point</translation>
    </message>
    <message>
        <source>Insert point</source>
        <translation>Insérer un point</translation>
    </message>
    <message>
        <source>Move point</source>
        <translation>Déplacer le point</translation>
    </message>
    <message>
        <source>Delete point</source>
        <translation>Supprimer le point</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::Workflow</name>
    <message>
        <source>1  Import</source>
        <translation>1  Importer</translation>
    </message>
    <message>
        <source>2  Segment</source>
        <translation>2  Segmenter</translation>
    </message>
    <message>
        <source>3  Mesh</source>
        <translation>3  Mailler</translation>
    </message>
    <message>
        <source>4  Plan</source>
        <translation>4  Planifier</translation>
    </message>
    <message>
        <source>5  Guide</source>
        <translation>5  Guider</translation>
    </message>
    <message>
        <source>6  Replay</source>
        <translation>6  Relire</translation>
    </message>
    <message>
        <source>Needs an image: import a CT first (step 1).</source>
        <translation>Nécessite une image : importez d&apos;abord un scanner (étape 1).</translation>
    </message>
    <message>
        <source>Needs a segmentation: segment the foam first (step 2).</source>
        <translation>Nécessite une segmentation : segmentez d&apos;abord la mousse (étape 2).</translation>
    </message>
    <message>
        <source>Needs a tissue mesh: mesh the segmentation first (step 3).</source>
        <translation>Nécessite un maillage du tissu : maillez d&apos;abord la segmentation (étape 3).</translation>
    </message>
    <message>
        <source>Next: import a CT (File → Open image or folder), or File → Open demo case.</source>
        <translation>Ensuite : importez un scanner (Fichier → Ouvrir une image ou un dossier), ou Fichier → Ouvrir le cas de démonstration.</translation>
    </message>
    <message>
        <source>Next: segment the foam, thread and markers (step 2).</source>
        <translation>Ensuite : segmentez la mousse, le fil et les marqueurs (étape 2).</translation>
    </message>
    <message>
        <source>Next: mesh the tissue (step 3).</source>
        <translation>Ensuite : maillez le tissu (étape 3).</translation>
    </message>
    <message>
        <source>Next: plan the trajectory: from the thread, or place points in the slices (step 4).</source>
        <translation>Ensuite : planifiez la trajectoire, à partir du fil ou en plaçant des points dans les coupes (étape 4).</translation>
    </message>
    <message>
        <source>Plan ready: check its clearance, run a dry run, and save the case.</source>
        <translation>Plan prêt : vérifiez sa marge, lancez un essai à blanc et enregistrez le cas.</translation>
    </message>
    <message>
        <source>Needs a planned path: plan the trajectory first (step 4).</source>
        <translation>Nécessite un trajet planifié : planifiez d&apos;abord la trajectoire (étape 4).</translation>
    </message>
</context>
<context>
    <name>needlesteer::ui::WorkflowController</name>
    <message>
        <source>Dry run cancelled after %1 commands.</source>
        <translation>Essai à blanc annulé après %1 commandes.</translation>
    </message>
    <message>
        <source>Generating the demo phantom…</source>
        <translation>Génération du fantôme de démonstration…</translation>
    </message>
    <message>
        <source>Demo phantom</source>
        <translation>Fantôme de démonstration</translation>
    </message>
    <message>
        <source>&lt;b&gt;Demo phantom&lt;/b&gt;: %1 × %2 × %3 voxels of %4 mm, generated.</source>
        <translation>&lt;b&gt;Fantôme de démonstration&lt;/b&gt; : %1 × %2 × %3 voxels de %4 mm, généré.</translation>
    </message>
    <message>
        <source>Importing %1…</source>
        <translation>Importation de %1…</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; (%2): %3 × %4 × %5 voxels, spacing %6 × %7 × %8 mm%9</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; (%2) : %3 × %4 × %5 voxels, espacement %6 × %7 × %8 mm%9</translation>
    </message>
    <message>
        <source>&lt;br&gt;Warnings:&lt;ul&gt;%1&lt;/ul&gt;</source>
        <translation>&lt;br&gt;Avertissements :&lt;ul&gt;%1&lt;/ul&gt;</translation>
    </message>
    <message>
        <source>Looking for DICOM series in %1…</source>
        <translation>Recherche des séries DICOM dans %1…</translation>
    </message>
    <message>
        <source>%1: no DICOM image series (%2 files examined, %3 not DICOM).</source>
        <translation>%1 : aucune série d&apos;images DICOM (%2 fichiers examinés, %3 non DICOM).</translation>
    </message>
    <message numerus="yes">
        <source>%n series found: choose one and import it.</source>
        <translation>
            <numerusform>%n série trouvée : choisissez-la et importez-la.</numerusform>
            <numerusform>%n séries trouvées : choisissez-en une et importez-la.</numerusform>
        </translation>
    </message>
    <message>
        <source>Segmentation needs the CT image: import one first.</source>
        <translation>La segmentation a besoin du scanner : importez-en un d&apos;abord.</translation>
    </message>
    <message>
        <source>Segmenting…</source>
        <translation>Segmentation…</translation>
    </message>
    <message>
        <source>Segmentation failed: %1</source>
        <translation>La segmentation a échoué : %1</translation>
    </message>
    <message>
        <source>Segmented: %1 markers, thread %2, %3 obstacle(s).</source>
        <translation>Segmenté : %1 marqueurs, fil %2, %3 obstacle(s).</translation>
    </message>
    <message>
        <source>not found</source>
        <translation>introuvable</translation>
    </message>
    <message>
        <source>found</source>
        <translation>trouvé</translation>
    </message>
    <message>
        <source>Meshing needs a segmentation: segment the image first.</source>
        <translation>Le maillage a besoin d&apos;une segmentation : segmentez d&apos;abord l&apos;image.</translation>
    </message>
    <message>
        <source>Meshing…</source>
        <translation>Maillage…</translation>
    </message>
    <message>
        <source>Meshing failed: %1</source>
        <translation>Le maillage a échoué : %1</translation>
    </message>
    <message>
        <source>the labels hold no foam</source>
        <translation>les étiquettes ne contiennent pas de mousse</translation>
    </message>
    <message>
        <source>Dry run: %1</source>
        <translation>Essai à blanc : %1</translation>
    </message>
    <message>
        <source>Running the closed loop…</source>
        <translation>Boucle fermée en cours…</translation>
    </message>
    <message>
        <source>Dry run: closed-loop insertion…</source>
        <translation>Essai à blanc : insertion en boucle fermée…</translation>
    </message>
    <message>
        <source>Dry run failed: %1</source>
        <translation>L&apos;essai à blanc a échoué : %1</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; after %2 commands. Predicted tip error: mean %3 mm, max %4 mm; depth %5 mm; closest approach to the obstacle %6 mm.</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; après %2 commandes. Erreur prédite de la pointe : moyenne %3 mm, max. %4 mm ; profondeur %5 mm ; plus courte distance à l&apos;obstacle %6 mm.</translation>
    </message>
    <message>
        <source>Target reachable</source>
        <translation>Cible atteignable</translation>
    </message>
    <message>
        <source>Target not reached (%1)</source>
        <translation>Cible non atteinte (%1)</translation>
    </message>
    <message>
        <source>The case&apos;s image %1 was not found: the slice views show the labels only.</source>
        <translation>L&apos;image du cas %1 est introuvable : les vues en coupe ne montrent que les étiquettes.</translation>
    </message>
    <message>
        <source>Loading the case&apos;s image…</source>
        <translation>Chargement de l&apos;image du cas…</translation>
    </message>
    <message>
        <source>The case&apos;s image could not be read: %1</source>
        <translation>L&apos;image du cas n&apos;a pas pu être lue : %1</translation>
    </message>
    <message>
        <source>The image found for this case has another geometry than the one it was planned on; not used.</source>
        <translation>L&apos;image trouvée pour ce cas n&apos;a pas la géométrie de celle sur laquelle il a été planifié ; elle n&apos;est pas utilisée.</translation>
    </message>
</context>
</TS>
